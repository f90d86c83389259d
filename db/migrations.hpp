#pragma once
// The schema migrations of db/migrations/, in order; migration k brings the schema to version k+1.

#include <string>
#include <vector>

namespace gouge::db {

const std::vector<std::string>& migrations();

}  // namespace gouge::db
