#include "tracker/predict/savitzky_golay.hpp"

#include <Eigen/Dense>
#include <string>

namespace riftlab::tracker {

Expected<std::vector<double>> savitzkyGolayCoefficients(int window, int order, int derivative, double eval_pos) {
    if (window < 1 || order < 0 || order >= window || derivative < 0 || derivative > order) {
        return makeError(ErrorCode::kInvalidArgument,
                         "Savitzky-Golay filter needs 0 <= derivative <= order < window (got window " +
                             std::to_string(window) + ", order " + std::to_string(order) + ", derivative " +
                             std::to_string(derivative) + ")");
    }
    // Design matrix J(i, j) = (i - eval_pos)^j. The fitted polynomial's j-th coefficient is row j of
    // (J^T J)^-1 J^T applied to y, and its d-th derivative at eval_pos is d! times coefficient d.
    Eigen::MatrixXd jac(window, order + 1);
    for (int i = 0; i < window; ++i) {
        double p = 1.0;
        for (int j = 0; j <= order; ++j) {
            jac(i, j) = p;
            p *= static_cast<double>(i) - eval_pos;
        }
    }
    const Eigen::MatrixXd normal = jac.transpose() * jac;
    const Eigen::MatrixXd pinv = normal.ldlt().solve(jac.transpose());  // (order+1) x window
    double factorial = 1.0;
    for (int k = 2; k <= derivative; ++k) factorial *= k;
    std::vector<double> c(static_cast<std::size_t>(window));
    for (int i = 0; i < window; ++i) c[static_cast<std::size_t>(i)] = factorial * pinv(derivative, i);
    return c;
}

}  // namespace riftlab::tracker
