#pragma once
// Every output of the apogee CLI, one header each (docs/reference/outputs.md): optimize,
// simulate, curve, dispersion and size, with the meta block they share.

#include "apogee/io/curve_output.hpp"
#include "apogee/io/dispersion_output.hpp"
#include "apogee/io/optimize_output.hpp"
#include "apogee/io/output_meta.hpp"
#include "apogee/io/simulate_output.hpp"
#include "apogee/io/size_output.hpp"
