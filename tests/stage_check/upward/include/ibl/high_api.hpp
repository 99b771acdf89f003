#pragma once
#include "ibl/low.hpp"
