#pragma once
#include <vector>

#include "low/low.h"
