#pragma once
/// \file
/// Module header: continuous boxes and mixed-radix product indexing.
#include <dtplan/space/box.hpp>
#include <dtplan/space/mixed_radix.hpp>
