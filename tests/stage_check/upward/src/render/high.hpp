#pragma once
#include "ibl/high_api.hpp"
#include "ibl/low.hpp"
