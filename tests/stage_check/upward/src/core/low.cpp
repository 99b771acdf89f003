// A core file that reaches up into the render stage: the check must refuse it.
#include "ibl/low.hpp"
#include "render/high.hpp"
