#pragma once
// The simulation box: periodic in X with length lx (or not periodic at all).

namespace gouge {

struct Box {
    bool periodic_x = true;
    double lx = 70.0;
};

}  // namespace gouge
