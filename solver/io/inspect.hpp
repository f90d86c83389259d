#pragma once
// A human-readable description of any file gouge wrote (run file or checkpoint).

#include <ostream>
#include <string>

namespace gouge {

void describe_file(const std::string& path, std::ostream& out);

}  // namespace gouge
