// A symmetric matrix stored by its lower envelope (each row from its first non-zero to the diagonal),
// factorized in place as L D L^T without pivoting. Why: the lines' iteration matrix, their inner nodes in
// order and the free points last, is banded but for those points' rows, so the envelope holds it with
// no fill beyond them, and its row-by-row LDL^T takes half the instructions of Eigen's SimplicialLDLT
// on the same pattern (the UMaineSemi's lines: 441 unknowns, about 12k instructions a factorization).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

namespace lumped {

class EnvelopeLdlt {
public:
    // `first[i]`: the first column of row i that can be non-zero (<= i)
    void set_pattern(const std::vector<int>& first) {
        first_ = first;
        offset_.resize(first.size());
        int stored = 0;
        for (std::size_t i = 0; i < first.size(); ++i) {
            offset_[i] = stored - first[i];
            stored += static_cast<int>(i) - first[i] + 1;
        }
        values_.assign(static_cast<std::size_t>(stored), 0.0);
    }
    int size() const { return static_cast<int>(first_.size()); }
    // the entry (i, j), j in [first[i], i]
    double& at(int i, int j) { return values_[offset_[i] + j]; }
    void zero() { std::fill(values_.begin(), values_.end(), 0.0); }

    // In place: L below the diagonal, D on it; false where a pivot is zero (as Eigen's LDLT reports it)
    bool factorize() {
        double* v = values_.data();
        for (int i = 0; i < size(); ++i) {
            const int fi = first_[i], ri = offset_[i];  // v[ri + j] is entry (i, j)
            for (int j = fi; j < i; ++j) {  // v[ri + k < j] holds L_ik D_k, v[rj + k] L_jk
                const int rj = offset_[j];
                double s = v[ri + j];
                for (int k = std::max(fi, first_[j]); k < j; ++k) s -= v[ri + k] * v[rj + k];
                v[ri + j] = s;
            }
            double d = v[ri + i];
            for (int j = fi; j < i; ++j) {
                const double l = v[ri + j] / v[offset_[j] + j];
                d -= v[ri + j] * l;
                v[ri + j] = l;
            }
            if (d == 0.0) return false;
            v[ri + i] = d;
        }
        return true;
    }

    // x <- (L D L^T)^-1 x
    void solve(double* x) const {
        const double* v = values_.data();
        for (int i = 0; i < size(); ++i) {
            double s = x[i];
            for (int k = first_[i]; k < i; ++k) s -= v[offset_[i] + k] * x[k];
            x[i] = s;
        }
        for (int i = 0; i < size(); ++i) x[i] /= v[offset_[i] + i];
        for (int i = size() - 1; i >= 0; --i)
            for (int k = first_[i]; k < i; ++k) x[k] -= v[offset_[i] + k] * x[i];
    }
    void solve(Eigen::VectorXd& x) const { solve(x.data()); }
    void solve(Eigen::MatrixXd& x) const {
        for (int c = 0; c < x.cols(); ++c) solve(x.col(c).data());
    }

private:
    std::vector<int> first_, offset_;  // per row: its first column, and values_[offset + j] its entry (i, j)
    std::vector<double> values_;
};

}  // namespace lumped
