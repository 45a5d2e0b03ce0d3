#pragma once
// The one upward include that the check must report with its file and line.
#include "high/high.h"
