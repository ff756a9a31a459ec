// The rotor's saved state, apart from rotor.cpp so that a new per-element state (blade modes, say)
// adds its lines here. Element geometry, inflow and solution are recomputed
// by every evaluation and are not state.
#include <cstdint>

#include "rotor.hpp"

namespace lf {

namespace {

// Every field of a section's dynamic stall, in one order for both directions.
template <class F>
void each_stall_field(StallState &s, F &&f) {
    f(s.started);
    for (double *x : {&s.alpha, &s.q, &s.q_f, &s.k_alpha_f, &s.k_q_f, &s.k_alpha_lag, &s.k_q_lag, &s.x1, &s.x2,
                      &s.cn_p, &s.d_p, &s.f_prime, &s.d_f, &s.f_prime_c, &s.d_f_c, &s.f_pp, &s.sigma1, &s.sigma3,
                      &s.c_v, &s.cn_v, &s.tau_v, &s.fs, &s.last.cl, &s.last.cd, &s.last.cm})
        f(*x);
}

}  // namespace

void Rotor::save(StateWriter &w) const {
    w.put(static_cast<std::uint64_t>(elements_.size()));
    for (const Element &el : elements_) {
        w.put(el.phi_guess.value), w.put(el.phi_guess.sin), w.put(el.phi_guess.cos), w.put(el.slope);
        for (int c = 0; c < 2; ++c) w.put(el.w_qs[c]), w.put(el.w_int[c]), w.put(el.w[c]);
        StallState stall = el.stall;
        each_stall_field(stall, [&w](const auto &x) { w.put(x); });
    }
    w.put(have_guess_), w.put(dbemt_started_), w.put(mean_induction_);
    w.put_matrix(rotor_force_), w.put_matrix(rotor_moment_), w.put_matrix(hub_wind_);
    w.put(static_cast<std::uint64_t>(tower_forces_.size()));
    for (const Vec3 &f : tower_forces_) w.put_matrix(f);
}

void Rotor::restore(StateReader &r) {
    r.expect_count(elements_.size(), "rotor: blade elements");
    for (Element &el : elements_) {
        r.get(el.phi_guess.value), r.get(el.phi_guess.sin), r.get(el.phi_guess.cos), r.get(el.slope);
        for (int c = 0; c < 2; ++c) r.get(el.w_qs[c]), r.get(el.w_int[c]), r.get(el.w[c]);
        each_stall_field(el.stall, [&r](auto &x) { r.get(x); });
    }
    r.get(have_guess_), r.get(dbemt_started_), r.get(mean_induction_);
    r.get_matrix(rotor_force_), r.get_matrix(rotor_moment_), r.get_matrix(hub_wind_);
    r.expect_count(tower_forces_.size(), "rotor: tower drag nodes");
    for (Vec3 &f : tower_forces_) r.get_matrix(f);
}

}  // namespace lf
