#pragma once
/// \file
/// Module header: discretisers (the paper's D: s → Z).
#include <dtplan/discretise/uniform_grid.hpp>
