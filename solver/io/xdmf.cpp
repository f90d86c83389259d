#include "io/xdmf.hpp"

#include "core/errors.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace gouge {

std::string xdmf_path_for(const std::string& h5_path) {
    std::filesystem::path p(h5_path);
    p.replace_extension(".xmf");
    return p.string();
}

void write_xdmf_sidecar(const std::string& h5_path, long n, double time) {
    const std::string path = xdmf_path_for(h5_path);
    const std::string file = std::filesystem::path(h5_path).filename().string();
    const std::string tmp = path + ".tmp";
    {
        errno = 0;
        std::ofstream out(tmp);
        if (!out) throw IoError(path + ": cannot write the XDMF sidecar" + os_cause());
        auto item = [&](const char* name, const char* type, int cols, const char* dataset) {
            out << "      <Attribute Name=\"" << name << "\" AttributeType=\"" << type
                << "\" Center=\"Node\">\n"
                << "        <DataItem Dimensions=\"" << n << (cols > 1 ? " 3" : "")
                << "\" NumberType=\"" << (std::string(dataset) == "/state/group" ? "Int" : "Float")
                << "\" Precision=\"" << (std::string(dataset) == "/state/group" ? 4 : 8)
                << "\" Format=\"HDF\">" << file << ":" << dataset << "</DataItem>\n"
                << "      </Attribute>\n";
        };
        out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
            << "    <Grid Name=\"particles\" GridType=\"Uniform\">\n"
            << "      <Time Value=\"" << time << "\"/>\n"
            << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
            << "      <Geometry GeometryType=\"XYZ\">\n"
            << "        <DataItem Dimensions=\"" << n
            << " 3\" NumberType=\"Float\" Precision=\"8\" "
            << "Format=\"HDF\">" << file << ":/state/position</DataItem>\n"
            << "      </Geometry>\n";
        item("radius", "Scalar", 1, "/state/radius");
        item("group", "Scalar", 1, "/state/group");
        item("velocity", "Vector", 3, "/state/velocity");
        item("angular_velocity", "Vector", 3, "/state/angular_velocity");
        out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
        out.close();
        if (!out) {
            std::remove(tmp.c_str());
            throw IoError(path + ": write failed" + os_cause());
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
        throw IoError(path + ": cannot rename the XDMF sidecar into place" + os_cause());
}

}  // namespace gouge
