#include "polar.hpp"

#include <cmath>

namespace lf {
namespace {

// Second derivatives of the natural cubic spline through (x, y).
std::vector<double> spline_curvatures(const std::vector<double> &x, const std::vector<double> &y) {
    const size_t n = x.size();
    std::vector<double> m(n, 0.0), c(n, 0.0);
    for (size_t i = 1; i + 1 < n; ++i) {
        double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
        double diag = 2.0 * (h0 + h1) - h0 * c[i - 1];
        double rhs = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0) - h0 * m[i - 1];
        c[i] = h1 / diag;
        m[i] = rhs / diag;
    }
    for (size_t i = n - 1; i-- > 1;) m[i] -= c[i] * m[i + 1];
    return m;
}

double spline_at(const std::vector<double> &x, const std::vector<double> &y, const std::vector<double> &m,
                 size_t i, double xi) {
    double h = x[i + 1] - x[i];
    double a = (x[i + 1] - xi) / h, b = (xi - x[i]) / h;
    return a * y[i] + b * y[i + 1] + ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * h * h / 6.0;
}

}  // namespace

Polar::Polar(const AirfoilTable &t, double step) {
    const auto &x = t.alpha;
    alpha0_ = x.front();
    inv_step_ = 1.0 / step;
    count_ = static_cast<int>(std::floor((x.back() - x.front()) / step)) + 1;
    last_ = count_ - 1;
    values_.resize(3 * static_cast<size_t>(count_));
    const std::vector<double> *cols[3] = {&t.cl, &t.cd, &t.cm};
    std::vector<double> curv[3];
    for (int k = 0; k < 3; ++k) curv[k] = x.size() > 2 ? spline_curvatures(x, *cols[k]) : std::vector<double>(x.size(), 0.0);
    size_t seg = 0;
    for (int j = 0; j < count_; ++j) {
        double a = alpha0_ + j * step;
        while (seg + 2 < x.size() && a > x[seg + 1]) ++seg;
        for (int k = 0; k < 3; ++k) values_[3 * j + k] = spline_at(x, *cols[k], curv[k], seg, a);
    }
}

}  // namespace lf
