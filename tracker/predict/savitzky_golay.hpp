// Savitzky-Golay (least-squares polynomial) filter coefficients for uniformly spaced samples. Positions are in
// sample units: sample i of a window of N sits at position i (0 = oldest, N-1 = newest); derivatives are per
// sample^d (divide by dt^d for SI). Pure; computed once in setParams(), never per sample.
#pragma once

#include <vector>

#include "base/expected.hpp"

namespace riftlab::tracker {

// Coefficients c[0..window-1] such that sum_i c[i] * y[i] is the derivative-th derivative, at position eval_pos,
// of the degree-`order` polynomial fitted by least squares to y[0..window-1]. eval_pos = window - 1 gives the
// causal end-point filter used for prediction; eval_pos = (window - 1) / 2 the classic centred tables.
// Errors (kInvalidArgument): window < 1, order < 0, order >= window, derivative < 0 or > order.
Expected<std::vector<double>> savitzkyGolayCoefficients(int window, int order, int derivative, double eval_pos);

}  // namespace riftlab::tracker
