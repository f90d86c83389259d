#pragma once
// The simulation box: periodic in X with length lx (or not periodic at all).

#include "scene/paper_parameters.hpp"

namespace gouge {

struct Box {
    bool periodic_x = true;
    double lx = paper::lx;
};

}  // namespace gouge
