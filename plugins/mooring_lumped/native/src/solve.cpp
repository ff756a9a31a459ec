// Statics, time steps and the coupled points' loads and stiffness.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "system.hpp"

namespace lumped {

namespace {

// Newton iterations after which a step still far from converged is split in two (a kink inside it, like
// a line going slack, makes Newton slow), and the most for any step
constexpr int kSplitAfter = 12, kMaxIterations = 50;

double largest(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

bool finite(const std::vector<Vec3>& x) {
    return std::all_of(x.begin(), x.end(), [](const Vec3& p) { return p.allFinite(); });
}

}  // namespace

void System::set_coupled(const double* positions, const double* velocities) {
    for (int c = 0; c < coupled_count(); ++c) {
        const Vec3 p(positions[3 * c], positions[3 * c + 1], positions[3 * c + 2]);
        const Vec3 v(velocities[3 * c], velocities[3 * c + 1], velocities[3 * c + 2]);
        if (!p.allFinite() || !v.allFinite()) throw std::invalid_argument("non-finite coupled point kinematics");
        coupled_x1_[c] = p, coupled_v1_[c] = v;
    }
    if (fresh_) place_committed();  // the first placement: this is where the system starts
    fresh_ = false;
}

void System::place_committed() {
    for (int c = 0; c < coupled_count(); ++c) {
        coupled_x0_[c] = x_[coupled_[c]] = xt_[coupled_[c]] = coupled_x1_[c];
        coupled_v0_[c] = v_[coupled_[c]] = vt_[coupled_[c]] = coupled_v1_[c];
    }
    evaluation_time_ = time_;
    evaluate(x_, v_, trial_loads_);  // loads of the state as it stands
}

// Coupled points at a fraction of the step: positions by the cubic Hermite of the end states,
// velocities its derivative.
void System::place_coupled(double f, double h, std::vector<Vec3>& x, std::vector<Vec3>& v) const {
    const double h00 = 2 * f * f * f - 3 * f * f + 1, h10 = f * f * f - 2 * f * f + f;
    const double h01 = -2 * f * f * f + 3 * f * f, h11 = f * f * f - f * f;
    const double d00 = 6 * f * f - 6 * f, d10 = 3 * f * f - 4 * f + 1, d01 = -d00, d11 = 3 * f * f - 2 * f;
    for (int c = 0; c < coupled_count(); ++c) {
        const Vec3 &x0 = coupled_x0_[c], &x1 = coupled_x1_[c], &v0 = coupled_v0_[c], &v1 = coupled_v1_[c];
        x[coupled_[c]] = h00 * x0 + h10 * h * v0 + h01 * x1 + h11 * h * v1;
        v[coupled_[c]] = h > 0 ? Vec3((d00 * x0 + d01 * x1) / h + d10 * v0 + d11 * v1) : v1;
    }
}

double System::statics(double tolerance, int max_iterations) {
    // Pseudo-transient continuation (Kelley & Keyes 1998): Newton on F(x) = 0 with M / tau^2 added to
    // the tangent stiffness, so that slack and grounded lines (a singular K) still converge from the
    // initial shape. Each step is globalised on the potential energy E (F = -dE/dx, a current's drag
    // held as a dead load over the step): M / tau^2 + K is positive definite while the segments pull,
    // so the step goes downhill in E, and it is halved until E falls by Armijo's fraction of what its
    // slope predicts. A whole step grows tau (2x, more as the residual falls), a halved one shrinks it.
    // Why: on a softening tension-strain table's soft branch the tangent is the table's local slope
    // (Line 1 of the CTMS: 1/650 of EA), so a step sized by it lands far up the stiff branch, and back;
    // taking every step cycled. The residual is no merit: from the start shape it has to grow (the
    // lines fall and stretch) while E falls.
    constexpr double kArmijo = 1e-4, kRounding = 1e-12;  // E's rounding: this much of its terms' sum
    constexpr int kHalvings = 40;
    in_statics_ = true;
    struct Leave {
        bool& flag;
        ~Leave() { flag = false; }
    } leave{in_statics_};
    place_committed();  // statics holds the coupled points where they were last set, at rest
    std::fill(v_.begin(), v_.end(), Vec3::Zero());
    for (Vec3& v : coupled_v0_) v.setZero();
    started_ = false;
    evaluation_time_ = time_;
    // keep each node's move within a segment length's fraction: a guard for the first, far steps
    double reach = 1.0;  // m
    for (const Line& line : lines_) reach = std::max(reach, line.l0);
    for (const Winch& winch : winches_) reach = std::max(reach, 0.1 * winch.length);
    double tau = 0.05, previous = -1, magnitude = 0, trial_magnitude = 0;
    Eigen::VectorXd residual(3 * unknown_count());
    std::vector<Vec3>& trial = scratch_x_;
    trial = x_;
    evaluate(x_, v_, loads_);
    double energy = potential(x_, loads_, magnitude);
    iterations_ = 0;
    for (;;) {
        for (int u = 0; u < unknown_count(); ++u) residual.segment<3>(3 * u) = loads_.force[unknown_nodes_[u]];
        const double r = largest(residual);
        if (r <= tolerance) break;
        if (iterations_ >= max_iterations) {
            error = "statics: residual " + std::to_string(r) + " N after " + std::to_string(iterations_) +
                    " iterations (tolerance " + std::to_string(tolerance) + " N)";
            throw std::runtime_error(error);
        }
        if (previous > 0) tau = std::min(1e4, tau * std::max(2.0, std::sqrt(previous / r)));  // a whole step
        previous = r;
        ++iterations_;
        try {
            factorize(loads_, 1.0 / (tau * tau), 0.0, 1.0);
        } catch (const std::runtime_error&) {  // slack parts leave K singular: lean on the mass term
            tau *= 0.1;
            previous = -1;
            continue;
        }
        delta_ = residual;
        envelope_.solve(delta_);
        delta_ *= std::min(1.0, 0.25 * reach / std::max(largest(delta_), 1e-300));
        double slope = 0, drag = 0;  // dE/ds along the step, and the drag's share of -slope
        for (int u = 0; u < unknown_count(); ++u) {
            slope -= residual.segment<3>(3 * u).dot(delta_.segment<3>(3 * u));
            drag += loads_.nonpotential[unknown_nodes_[u]].dot(delta_.segment<3>(3 * u));
        }
        double step = 1.0;
        bool accepted = false;
        for (int halving = 0; slope < 0 && halving <= kHalvings; ++halving, step *= 0.5) {
            for (int n : unknown_nodes_) trial[n] = x_[n] + step * delta_.segment<3>(3 * unknown_[n]);
            evaluate(trial, v_, loads_);
            const double e = potential(trial, loads_, trial_magnitude);
            const double change = e - energy - step * drag;
            if (change <= kArmijo * step * slope + kRounding * std::max(magnitude, trial_magnitude)) {
                accepted = true;
                energy = e, magnitude = trial_magnitude;
                break;
            }
        }
        if (!accepted) {  // an indefinite tangent, or no fall along the step: more pseudo-time damping
            tau *= 0.1;
            previous = -1;
            evaluate(x_, v_, loads_);  // loads_ holds the last trial's
            continue;
        }
        std::swap(x_, trial);  // a non-finite trial has no finite energy: never taken
        if (step < 1) {        // a small tau's step goes as tau^2
            tau *= std::sqrt(step);
            previous = -1;
        }
    }
    std::fill(a_.begin(), a_.end(), Vec3::Zero());
    evaluate(x_, v_, loads_);
    for (int n = 0; n < node_count(); ++n) {
        force_n_[n] = loads_.force[n];
        inertia_n_[n].setZero();
    }
    xt_ = x_, vt_ = v_, at_ = a_;
    trial_loads_ = loads_;
    trial_ = false;
    fresh_ = false;
    return largest(residual);
}

void System::step(double h, bool commit) {
    if (!(h > 0)) throw std::invalid_argument("the step must be > 0");
    if (!started_) {  // the committed state's loads and accelerations, once
        evaluation_time_ = time_;
        evaluate(x_, v_, loads_);
        for (int n = 0; n < node_count(); ++n) {
            force_n_[n] = loads_.force[n];
            inertia_n_[n] = force_n_[n];  // M a = F at the start (accelerations from rest or statics)
            if (unknown_[n] >= 0) a_[n] = loads_.mass[n].ldlt().solve(force_n_[n]);
        }
        started_ = true;
    }
    // Another trial of the same whole step (the host's next Newton iterate) starts from the last one's
    // accelerations: the coupled points moved little, so Newton here needs an iteration or none.
    const bool warm = trial_ && step_ == h && pieces_ == 1;
    step_ = h;
    fresh_ = false;
    evaluation_time_ = time_ + h;
    if (scheme_ == LM_IMPLICIT)
        implicit_step(h, warm);
    else
        explicit_step(h);
    if (!finite(xt_) || !finite(vt_)) throw std::runtime_error("the mooring diverged (non-finite node states)");
    trial_ = true;
    if (commit) this->commit();
}

void System::commit() {
    if (!trial_) throw std::invalid_argument("commit: no step to keep");
    x_ = xt_, v_ = vt_, a_ = at_;
    loads_ = trial_loads_;
    for (int n = 0; n < node_count(); ++n) {
        force_n_[n] = loads_.force[n];
        inertia_n_[n] = loads_.mass[n] * a_[n];
    }
    coupled_x0_ = coupled_x1_, coupled_v0_ = coupled_v1_;
    time_ += step_;
    trial_ = false;
    pieces_ = min_pieces_;  // the next step tries the fewest pieces first
}

void System::implicit_step(double h, bool warm) {
    // In `min_pieces_` pieces first (1: whole); where Newton fails (a line going slack inside the step)
    // the step again in twice as many, up to `max_pieces_`, the coupled points on their Hermite path. The
    // host's later trials of the same step start from as many pieces, so that the loads it iterates
    // on stay one smooth function of its trial state.
    for (;; pieces_ *= 2) {
        evaluation_time_ = time_ + h / pieces_;
        bool converged = implicit_piece(h / pieces_, 1.0 / pieces_, h, x_, v_, a_, inertia_n_, force_n_, warm);
        warm = false;  // a split step starts afresh
        for (int k = 1; converged && k < pieces_; ++k) {
            piece_x_ = xt_, piece_v_ = vt_, piece_a_ = at_, piece_force_ = trial_loads_.force;
            for (int n = 0; n < node_count(); ++n) piece_inertia_[n] = trial_loads_.mass[n] * at_[n];
            evaluation_time_ = time_ + h * (k + 1) / pieces_;
            converged = implicit_piece(h / pieces_, double(k + 1) / pieces_, h, piece_x_, piece_v_, piece_a_,
                                       piece_inertia_, piece_force_, false);
        }
        evaluation_time_ = time_ + h;
        if (converged) break;
        if (pieces_ >= max_pieces_) {
            std::string where = pieces_ > 1 ? ", even in " + std::to_string(pieces_) + " pieces of the step" : "";
            throw std::runtime_error("mooring: no convergence in " + std::to_string(kMaxIterations) +
                                     " Newton iterations" + where + " (last position correction " +
                                     std::to_string(last_correction_) + " m); try a smaller step" +
                                     (max_pieces_ == 1 ? " or let the steps split (max_pieces)" : ""));
        }
    }
    for (int c = 0; c < coupled_count(); ++c) at_[coupled_[c]] = (coupled_v1_[c] - coupled_v0_[c]) / h;
}

bool System::implicit_piece(double h, double fraction, double whole, const std::vector<Vec3>& x0,
                            const std::vector<Vec3>& v0, const std::vector<Vec3>& a0,
                            const std::vector<Vec3>& inertia0, const std::vector<Vec3>& force0, bool warm) {
    // Newton on the end accelerations a, the Jacobian J refreshed every iteration. With x = x_pred + b h^2 a
    // the residual r is the gradient in x of the step's incremental potential
    //   Phi = (1 - am) b h^2 / 2 a.M a + b h^2 (am M a0 - af F0).a + (1 - af) (E(x) - W),
    // E the lines' potential energy and W the work of the loads with no potential (damping, drag, friction,
    // the waves), taken by the trapezoid along each correction, M held at the iterate's. J is positive
    // definite, so the correction goes downhill in Phi; it is halved until Phi falls by Armijo's fraction
    // of its predicted fall (E's terms are convex in the nodes: slack-taut kinks cannot trap the halving).
    // Why: at a kink (a wire or the auxiliary chain going slack, the clump's support switching between
    // them) a whole correction sized by one side's stiffness (1e9 N wires on a 390 t clump) lands far on
    // the other side, and back; the residual's norm is no merit across a kink and let it cycle.
    constexpr double kArmijo = 1e-4, kRounding = 1e-12;  // E's rounding: this much of its terms' sum
    constexpr int kHalvings = 30;
    const double am = am_, af = af_, g = gamma_, b = beta_, bh2 = b * h * h;
    std::vector<Vec3>& x = xt_;
    std::vector<Vec3>& v = vt_;
    std::vector<Vec3>& a = at_;
    x = x0, v = v0;
    place_coupled(fraction, whole, x, v);
    if (!warm)  // else a (at_) holds the last trial's
        for (int u = 0; u < unknown_count(); ++u) a[unknown_nodes_[u]] = a0[unknown_nodes_[u]];
    const auto residual = [&]() {
        for (int u = 0; u < unknown_count(); ++u) {
            const int n = unknown_nodes_[u];
            x[n] = x0[n] + h * v0[n] + h * h * ((0.5 - b) * a0[n] + b * a[n]);
            v[n] = v0[n] + h * ((1 - g) * a0[n] + g * a[n]);
        }
        evaluate(x, v, trial_loads_);
        for (int u = 0; u < unknown_count(); ++u) {
            const int n = unknown_nodes_[u];
            rhs_.segment<3>(3 * u) = (1 - am) * trial_loads_.mass[n] * a[n] + am * inertia0[n] -
                                     (1 - af) * trial_loads_.force[n] - af * force0[n];
        }
    };
    residual();
    double magnitude = 0, trial_magnitude = 0;
    double energy = potential(x, trial_loads_, magnitude);
    iterations_ = 0;
    bool full_step = false;  // the last correction was taken whole: J at its start is J here, nearly
    for (;;) {
        if (full_step) {
            // Converged already by the last iterate's J? Near the root the correction it gives is the
            // current J's within a few per cent (0.9-1.07 of it below 1e-5 m, the UMaineSemi's lines in
            // Case B), so half the tolerance on it spares the factorization that would only confirm
            // convergence, a third of them; a kink the last correction crossed shows as a halving.
            delta_ = rhs_;
            envelope_.solve(delta_);
            last_correction_ = bh2 * largest(delta_);
            if (last_correction_ <= 0.5 * tolerance_) return true;
        }
        factorize(trial_loads_, 1 - am, (1 - af) * g * h, (1 - af) * b * h * h);
        delta_ = rhs_;
        envelope_.solve(delta_);
        last_correction_ = bh2 * largest(delta_);
        if (last_correction_ <= tolerance_) return true;  // the evaluated state is the step's end
        ++iterations_;  // slow and still far off (a kink inside the step): split it; slow but close: go on
        const bool stuck = max_pieces_ > 1 && iterations_ > kSplitAfter && last_correction_ > 1e3 * tolerance_;
        if (stuck || iterations_ > kMaxIterations || !std::isfinite(last_correction_)) return false;
        // Phi along a - s delta: its slope at s = 0, the inertia's terms in s and s^2, the dead loads' and
        // the non-potential loads' work at s = 0, all per unit s
        double slope = 0, inertia = 0, curvature = 0, dead = 0, work = 0;
        for (int u = 0; u < unknown_count(); ++u) {
            const int n = unknown_nodes_[u];
            const Vec3 d = delta_.segment<3>(3 * u), md = trial_loads_.mass[n] * d;
            slope -= bh2 * rhs_.segment<3>(3 * u).dot(d);
            inertia -= md.dot(a[n]);
            curvature += md.dot(d);
            dead -= bh2 * (am * inertia0[n] - af * force0[n]).dot(d);
            work -= bh2 * trial_loads_.nonpotential[n].dot(d);
        }
        double step = 1.0;
        for (int halving = 0;; ++halving, step *= 0.5) {
            for (int u = 0; u < unknown_count(); ++u) a[unknown_nodes_[u]] -= step * delta_.segment<3>(3 * u);
            residual();
            const double e = potential(x, trial_loads_, trial_magnitude);
            double trial_work = 0;
            for (int u = 0; u < unknown_count(); ++u)
                trial_work -= bh2 * trial_loads_.nonpotential[unknown_nodes_[u]].dot(delta_.segment<3>(3 * u));
            const double change = (1 - am) * bh2 * step * (inertia + 0.5 * step * curvature) + step * dead +
                                  (1 - af) * (e - energy - 0.5 * step * (work + trial_work));
            const double rounding = kRounding * (1 - af) * std::max(magnitude, trial_magnitude);
            if (change <= kArmijo * step * slope + rounding) {  // a non-finite trial fails it
                energy = e, magnitude = trial_magnitude;
                full_step = halving == 0;
                break;
            }
            for (int u = 0; u < unknown_count(); ++u) a[unknown_nodes_[u]] += step * delta_.segment<3>(3 * u);
            if (halving == kHalvings || !(slope < 0)) return false;  // no fall along J^-1 r: split the step
        }
    }
}

void System::accelerations(const std::vector<Vec3>& x, const std::vector<Vec3>& v, std::vector<Vec3>& a,
                           Loads& work) {
    evaluate(x, v, work);
    for (int u = 0; u < unknown_count(); ++u) {
        const int n = unknown_nodes_[u];
        a[n] = work.mass[n].ldlt().solve(work.force[n]);
    }
}

void System::explicit_step(double h) {
    // Midpoint (second-order Runge-Kutta) sub-steps, the coupled points moving on their Hermite path.
    const int count = std::max(1, static_cast<int>(std::ceil(h / max_substep_ - 1e-9)));
    const double dt = h / count;
    std::vector<Vec3>&x = xt_, &v = vt_, &a = at_, &xm = scratch_x_, &vm = scratch_v_, &am = scratch_a_;
    x = x_, v = v_, xm = x_, vm = v_, am = a_;
    for (int s = 0; s < count; ++s) {
        place_coupled(double(s) / count, h, x, v);
        evaluation_time_ = time_ + s * dt;
        accelerations(x, v, a, trial_loads_);
        xm = x, vm = v;
        for (int n : unknown_nodes_) {
            xm[n] = x[n] + 0.5 * dt * v[n];
            vm[n] = v[n] + 0.5 * dt * a[n];
        }
        place_coupled((s + 0.5) / count, h, xm, vm);
        evaluation_time_ = time_ + (s + 0.5) * dt;
        accelerations(xm, vm, am, trial_loads_);
        for (int n : unknown_nodes_) {
            x[n] += dt * vm[n];
            v[n] += dt * am[n];
        }
    }
    place_coupled(1.0, h, x, v);
    evaluation_time_ = time_ + h;
    accelerations(x, v, a, trial_loads_);
    for (int c = 0; c < coupled_count(); ++c) a[coupled_[c]] = (coupled_v1_[c] - coupled_v0_[c]) / h;
    iterations_ = count;
}

void System::coupled_forces(double* out) const {
    // the lines' pull on each coupled point, less the inertia of the line mass lumped there
    for (int c = 0; c < coupled_count(); ++c) {
        const int n = coupled_[c];
        const Vec3 f = trial_loads_.force[n] - trial_loads_.mass[n] * at_[n];
        for (int i = 0; i < 3; ++i) out[3 * c + i] = f[i];
    }
}

void System::coupled_stiffness(bool dynamic, double h, double* out) {
    // K_cc - K_cf S^-1 K_fc with S the free nodes' static tangent (a little mass keeps a slack line
    // regular), or the implicit step's iteration matrix scaled to displacements.
    const int nc = coupled_count(), nu = unknown_count();
    const Loads& loads = trial_loads_;
    std::vector<int> slot(node_count(), -1);
    for (int c = 0; c < nc; ++c) slot[coupled_[c]] = c;
    Eigen::MatrixXd kcc = Eigen::MatrixXd::Zero(3 * nc, 3 * nc), kfc = Eigen::MatrixXd::Zero(3 * nu, 3 * nc);
    for (int c = 0; c < nc; ++c) kcc.block<3, 3>(3 * c, 3 * c) += loads.stiffness[coupled_[c]];
    for (std::size_t s = 0; s < segments_.size(); ++s) {
        const auto [na, nb] = segments_[s];
        const Mat3& k = loads.segment_stiffness[s];
        for (const auto& [p, q] : {std::pair{na, nb}, std::pair{nb, na}}) {
            if (slot[p] < 0) continue;
            kcc.block<3, 3>(3 * slot[p], 3 * slot[p]) += k;
            if (slot[q] >= 0) kcc.block<3, 3>(3 * slot[p], 3 * slot[q]) -= k;
            if (unknown_[q] >= 0) kfc.block<3, 3>(3 * unknown_[q], 3 * slot[p]) -= k;
        }
    }
    for (std::size_t w = 0; w < winches_.size(); ++w) {
        const std::vector<int>& path = winches_[w].path;
        for (std::size_t a = 0; a < path.size(); ++a)
            for (std::size_t b = 0; b < path.size(); ++b) {
                const int p = path[a], q = path[b];
                if (slot[q] < 0) continue;
                const Mat3 k = winch_block(loads, w, a, b, 0.0, 1.0);
                if (slot[p] >= 0) kcc.block<3, 3>(3 * slot[p], 3 * slot[q]) += k;
                if (unknown_[p] >= 0) kfc.block<3, 3>(3 * unknown_[p], 3 * slot[q]) += k;
            }
    }
    double weight = 1.0;
    if (nu > 0) {
        if (dynamic) {
            if (!(h > 0)) throw std::invalid_argument("the dynamic stiffness needs a step > 0");
            const double b = beta_, g = gamma_;
            factorize(loads, (1 - am_) / (b * h * h), (1 - af_) * g / (b * h), 1 - af_);
            weight = 1 - af_;
        } else {
            factorize(loads, 1e-12, 0.0, 1.0);
        }
        Eigen::MatrixXd response = kfc;
        envelope_.solve(response);
        kcc -= weight * kfc.transpose() * response;
    }
    for (int i = 0; i < 3 * nc; ++i)
        for (int j = 0; j < 3 * nc; ++j) out[3 * nc * i + j] = kcc(i, j);
}

void System::line_nodes(int line, double* out) const {
    const Line& l = lines_.at(line);
    for (int k = 0; k <= l.spec.segments; ++k)
        for (int i = 0; i < 3; ++i) out[3 * k + i] = xt_[l.node(k)][i];
}

void System::line_tensions(int line, double* out) const {
    const Line& l = lines_.at(line);
    for (int k = 0; k < l.spec.segments; ++k) out[k] = trial_loads_.tension[l.first_segment + k];
}

void System::line_end_forces(int line, double* end_a, double* end_b) const {
    const Line& l = lines_.at(line);
    for (int e = 0; e < 2; ++e) {
        const int point = e == 0 ? l.spec.point_a : l.spec.point_b;
        const Vec3 f = trial_loads_.end_force[2 * line + e] - trial_loads_.end_mass[2 * line + e] * at_[point];
        for (int i = 0; i < 3; ++i) (e == 0 ? end_a : end_b)[i] = f[i];
    }
}

void System::energy(double& kinetic, double& potential) const {
    kinetic = 0;
    for (int n : unknown_nodes_) kinetic += 0.5 * vt_[n].dot(trial_loads_.mass[n] * vt_[n]);
    double magnitude;
    potential = this->potential(xt_, trial_loads_, magnitude);
}

double System::potential(const std::vector<Vec3>& x, const Loads& loads, double& magnitude) const {
    double total = 0;
    magnitude = 0;
    const auto add = [&](double term) { total += term, magnitude += std::abs(term); };
    const double rho = env_.water_density, g = env_.gravity;
    for (const Line& line : lines_) {
        const lm_line& s = line.spec;
        const double wet = (s.mass_per_length - rho * line.area) * g;
        for (int k = 0; k <= s.segments; ++k) {
            const double share = (k == 0 || k == s.segments) ? 0.5 * line.l0 : line.l0;
            const Vec3& p = x[line.node(k)];
            add(wet * share * p.z());
            const double below = (seabed_height(p) - p.z()) * normal_.z(), soft = line.contact_softening;
            if (soft > 0 || below > 0) {  // the integral of the smoothed contact force over the depth
                const double root = std::sqrt(below * below + soft * soft);
                // below + root without cancelling far above the seabed (statics compares energies)
                const double sum = below >= 0 ? below + root : soft * soft / (root - below);
                const double integral = soft > 0 ? 0.25 * (below * sum + soft * soft * std::log(sum / soft)) : 0.5 * below * below;
                add(env_.seabed_stiffness * s.diameter * share * integral);
            }
        }
        for (int k = 0; k < s.segments; ++k) {
            const auto [na, nb] = segments_[line.first_segment + k];
            const double stretch = (x[nb] - x[na]).norm() - line.l0;
            if (stretch > 0 && line.strain.empty()) add(0.5 * s.ea / line.l0 * stretch * stretch);
            if (stretch > 0 && !line.strain.empty()) {  // the table's tension integrated over the strain
                const double e = stretch / line.l0;
                double work = 0, previous = 0;
                for (std::size_t k = 1; k < line.strain.size() && previous < e; ++k) {
                    const double upto = (k + 1 == line.strain.size()) ? e : std::min(e, line.strain[k]);
                    if (upto > previous) {
                        const double mid = 0.5 * (previous + upto);
                        work += line.elastic(mid).first * (upto - previous);  // linear pieces: midpoint is exact
                    }
                    previous = upto;
                }
                add(work * line.l0);
            }
        }
    }
    for (int p = 0; p < point_count(); ++p) add((points_[p].mass - rho * points_[p].volume) * g * x[p].z());
    for (std::size_t w = 0; w < winches_.size(); ++w) {  // a constant tension's work, or the wire's strain
        const double length = loads.winch_length[w], unstretched = loads.winch_unstretched[w];
        if (winches_[w].mode == LM_WINCH_TENSION)
            add(winches_[w].value * length);
        else if (length > unstretched)
            add(0.5 * winches_[w].ea / unstretched * (length - unstretched) * (length - unstretched));
    }
    return total;
}

void System::point_state(int point, double* position, double* velocity) const {
    for (int i = 0; i < 3; ++i) {
        position[i] = xt_.at(point)[i];
        velocity[i] = vt_.at(point)[i];
    }
}

}  // namespace lumped
