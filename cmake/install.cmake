# `cmake --install build --prefix P`: the programs in P/bin, the report scripts and the example
# campaigns (with their scenes) in P/share/gouge, the Python package `gouge` where the system's
# python3 looks for packages under P (docs/how-to/install.md).
#
# `campaign report` finds its scripts at <its folder>/../share/gouge/reports. The build tree gets
# the same layout as a link to the source reports/, so no source path is compiled into a binary.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/gouge)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/reports ${CMAKE_BINARY_DIR}/share/gouge/reports SYMBOLIC)

# Debian's python3 searches P/lib/python3.X/dist-packages (for P = /usr/local); other systems'
# interpreters differ: set GOUGE_PYTHON_INSTALL_DIR (relative to the prefix) to theirs.
find_program(GOUGE_INSTALL_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GOUGE_INSTALL_PYTHON)
    find_program(GOUGE_INSTALL_PYTHON NAMES python3)
endif()
set(python_version "3")
if(GOUGE_INSTALL_PYTHON)
    execute_process(COMMAND ${GOUGE_INSTALL_PYTHON} -c
                            "import sys; print('%d.%d' % sys.version_info[:2])"
                    OUTPUT_VARIABLE python_version OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
set(GOUGE_PYTHON_INSTALL_DIR "lib/python${python_version}/dist-packages"
    CACHE STRING "Where the Python package gouge is installed, relative to the prefix")

install(TARGETS dem campaign RUNTIME DESTINATION bin)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/reports/ DESTINATION share/gouge/reports
        FILES_MATCHING PATTERN "*.py" PATTERN "README.md" PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/campaigns/ DESTINATION share/gouge/campaigns
        FILES_MATCHING PATTERN "*.json" PATTERN "README.md")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/python/gouge DESTINATION ${GOUGE_PYTHON_INSTALL_DIR}
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(FILES ${CMAKE_SOURCE_DIR}/LICENSE ${CMAKE_SOURCE_DIR}/CITATION.cff
              ${CMAKE_SOURCE_DIR}/CHANGELOG.md DESTINATION share/doc/gouge)
