#include "model.hpp"

#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>

namespace lf {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Splits the text into lines and whitespace-separated tokens, dropping
// comments (from '#') and blank lines, and keeps the line numbers.
class Lexer {
  public:
    explicit Lexer(std::string_view text) {
        int number = 0;
        size_t start = 0;
        while (start <= text.size()) {
            size_t end = text.find('\n', start);
            if (end == std::string_view::npos) end = text.size();
            ++number;
            std::string_view line = text.substr(start, end - start);
            size_t hash = line.find('#');
            if (hash != std::string_view::npos) line = line.substr(0, hash);
            std::vector<std::string> tokens;
            std::istringstream in{std::string(line)};
            for (std::string tok; in >> tok;) tokens.push_back(tok);
            if (!tokens.empty()) lines_.push_back({number, std::move(tokens)});
            start = end + 1;
        }
    }
    bool done() const { return pos_ >= lines_.size(); }
    const std::vector<std::string> &tokens() const { return lines_[pos_].tokens; }
    int number() const { return done() ? last_number() : lines_[pos_].number; }
    void next() { ++pos_; }

  private:
    struct Line {
        int number;
        std::vector<std::string> tokens;
    };
    int last_number() const { return lines_.empty() ? 0 : lines_.back().number; }
    std::vector<Line> lines_;
    size_t pos_ = 0;
};

struct ParseError {
    std::string message;
};

[[noreturn]] void fail(int line, const std::string &what) {
    throw ParseError{"line " + std::to_string(line) + ": " + what};
}

double to_number(const std::string &tok, int line, const std::string &what) {
    char *end = nullptr;
    double v = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0' || !std::isfinite(v))
        fail(line, what + ": expected a finite number, got '" + tok + "'");
    return v;
}

int to_count(const std::string &tok, int line, const std::string &what, int lo, int hi) {
    double v = to_number(tok, line, what);
    if (v != std::floor(v) || v < lo || v > hi)
        fail(line, what + ": expected an integer in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "], got '" + tok + "'");
    return static_cast<int>(v);
}

bool to_flag(const std::string &tok, int line, const std::string &what) {
    if (tok == "1" || tok == "true") return true;
    if (tok == "0" || tok == "false") return false;
    fail(line, what + ": expected 0 or 1, got '" + tok + "'");
}

void require_tokens(const Lexer &lx, size_t n, const std::string &what) {
    if (lx.tokens().size() != n)
        fail(lx.number(), what + ": expected " + std::to_string(n) + " values, got " +
                              std::to_string(lx.tokens().size()));
}

void read_blade(Lexer &lx, TurbineModel &m, int count) {
    m.nodes.resize(count);
    for (int i = 0; i < count; ++i) {
        if (lx.done()) fail(lx.number(), "blade_nodes: table ends after " + std::to_string(i) + " of " + std::to_string(count) + " rows");
        require_tokens(lx, 7, "blade node " + std::to_string(i + 1) +
                                  " (span curve_ac sweep_ac curve_ang_deg twist_deg chord airfoil)");
        const auto &t = lx.tokens();
        int ln = lx.number();
        BladeNode &n = m.nodes[i];
        n.span = to_number(t[0], ln, "blade node span");
        n.curve_ac = to_number(t[1], ln, "blade node curve_ac");
        n.sweep_ac = to_number(t[2], ln, "blade node sweep_ac");
        n.curve_ang = to_number(t[3], ln, "blade node curve_ang_deg") * kDeg;
        n.twist = to_number(t[4], ln, "blade node twist_deg") * kDeg;
        n.chord = to_number(t[5], ln, "blade node chord");
        n.airfoil = to_count(t[6], ln, "blade node airfoil", 1, 100000) - 1;
        if (n.chord <= 0) fail(ln, "blade node chord: expected > 0, got '" + t[5] + "'");
        if (i > 0 && n.span <= m.nodes[i - 1].span)
            fail(ln, "blade node span: expected increasing spans, got " + t[0] + " after " +
                         std::to_string(m.nodes[i - 1].span));
        lx.next();
    }
}

// The `unsteady` line of an airfoil: its dynamic-stall constants in this order (angles in degrees).
constexpr const char *kUnsteadyKeys[] = {"alpha0_deg", "alpha1_deg", "alpha2_deg", "eta_e", "cn_alpha", "t_f0",
                                         "t_v0", "t_p", "t_vl", "b1", "b2", "b5", "a1", "a2", "a5", "cn1", "cn2",
                                         "st_sh", "cd0", "cm0", "x_cp_bar", "cutout_deg", "filter_cutoff"};
constexpr int kUnsteadyCount = sizeof kUnsteadyKeys / sizeof kUnsteadyKeys[0];

void read_unsteady(Lexer &lx, UnsteadyConstants &u, const std::string &what) {
    require_tokens(lx, 1 + kUnsteadyCount, what + " unsteady (" + std::to_string(kUnsteadyCount) + " constants)");
    const auto &t = lx.tokens();
    const int ln = lx.number();
    double v[kUnsteadyCount];
    for (int i = 0; i < kUnsteadyCount; ++i) v[i] = to_number(t[1 + i], ln, what + " unsteady " + kUnsteadyKeys[i]);
    u = {v[0] * kDeg, v[1] * kDeg, v[2] * kDeg, v[3],  v[4],  v[5],  v[6],  v[7],  v[8],  v[9],         v[10], v[11],
         v[12],       v[13],       v[14],       v[15], v[16], v[17], v[18], v[19], v[20], v[21] * kDeg, v[22]};
    const int positive[] = {4, 5, 6, 7, 8, 9, 10, 12, 13, 17, 22};  // slopes, time constants, Wagner, Strouhal, cut-off
    for (int i : positive)
        if (!(v[i] > 0)) fail(ln, what + " unsteady " + kUnsteadyKeys[i] + ": expected > 0, got '" + t[1 + i] + "'");
    if (!(u.alpha1 > u.alpha0 && u.alpha2 < u.alpha0))
        fail(ln, what + " unsteady: expected alpha2_deg < alpha0_deg < alpha1_deg");
    if (!(u.cn1 > 0 && u.cn2 < 0)) fail(ln, what + " unsteady: expected cn1 > 0 > cn2");
    lx.next();
}

void read_airfoil(Lexer &lx, AirfoilTable &af, int rows, int index) {
    std::string what = "airfoil " + std::to_string(index + 1);
    if (!lx.done() && lx.tokens()[0] == "unsteady") {
        read_unsteady(lx, af.unsteady, what);
        af.has_unsteady = true;
    }
    for (int i = 0; i < rows; ++i) {
        if (lx.done()) fail(lx.number(), what + ": table ends after " + std::to_string(i) + " of " + std::to_string(rows) + " rows");
        require_tokens(lx, 4, what + " row (alpha_deg cl cd cm)");
        const auto &t = lx.tokens();
        int ln = lx.number();
        double a = to_number(t[0], ln, what + " alpha_deg") * kDeg;
        if (!af.alpha.empty() && a <= af.alpha.back())
            fail(ln, what + " alpha_deg: expected strictly increasing angles, got " + t[0]);
        af.alpha.push_back(a);
        af.cl.push_back(to_number(t[1], ln, what + " cl"));
        af.cd.push_back(to_number(t[2], ln, what + " cd"));
        af.cm.push_back(to_number(t[3], ln, what + " cm"));
        lx.next();
    }
}

void check_model(const TurbineModel &m, int end_line) {
    auto bad = [&](const std::string &s) { fail(end_line, "inconsistent model: " + s); };
    if (m.tip_radius <= 0) bad("tip_radius must be > 0");
    if (m.hub_radius < 0 || m.hub_radius >= m.tip_radius) bad("hub_radius must be in [0, tip_radius)");
    if (m.nodes.size() < 2) bad("at least 2 blade nodes are needed");
    if (m.airfoils.empty()) bad("no airfoil tables");
    if (m.time_step <= 0) bad("time_step must be > 0");
    if (m.bem.dbemt_mode == 1 && !(m.bem.tau1_const > 0)) bad("dbemt_mode 1 needs tau1_const > 0");
    if (m.bem.ua_mode != 0 && m.bem.ua_mode != 3 && m.bem.ua_mode != 6)
        bad("ua_mode must be 0 (off), 3 (Beddoes-Leishman) or 6 (Oye), got " + std::to_string(m.bem.ua_mode));
    if (!(m.bem.ua_start_rad >= 0 && m.bem.ua_start_rad <= m.bem.ua_end_rad && m.bem.ua_end_rad <= 1))
        bad("expected 0 <= ua_start_rad <= ua_end_rad <= 1");
    if (!(m.bem.speed_of_sound > 0)) bad("speed_of_sound must be > 0");
    if ((m.bem.tower_potential || m.bem.tower_shadow || m.bem.tower_drag) && m.tower.size() < 2)
        bad("tower_potential, tower_shadow and tower_drag need a tower_nodes table");
    if (m.air_density <= 0) bad("air_density must be > 0");
    if (m.tower_flexible()) {
        const auto &st = m.tower_stations;
        if (st.size() < 2) bad("a tower bending DOF needs a tower_stations table");
        if (std::fabs(st.front().fraction) > 1e-9 || std::fabs(st.back().fraction - 1.0) > 1e-9)
            bad("tower_stations must run from fraction 0 to 1");
        if (!(m.tower_length > 0)) bad("a tower bending DOF needs tower_length > 0");
        static const char *const names[4] = {"tower_fa_mode1", "tower_fa_mode2", "tower_ss_mode1", "tower_ss_mode2"};
        for (int i = 0; i < 4; ++i) {
            if (!m.tower_dof[i]) continue;
            double sum = 0.0;
            for (double c : m.tower_modes[i]) sum += c;
            // 5e-3: decks print coefficients of hundreds to a few digits (the NREL 5 MW's SS2 sums to 0.999)
            if (std::fabs(sum - 1.0) > 5e-3) bad(std::string(names[i]) + ": the coefficients must add up to 1 (the top deflection)");
        }
        for (double d : m.tower_damping)
            if (d < 0) bad("tower damping ratios must be >= 0");
        for (double t : m.tower_tuner)
            if (!(t > 0)) bad("tower stiffness tuners must be > 0");
    }
    if (m.blade_flexible()) {
        const auto &st = m.blade_stations;
        if (st.size() < 2) bad("a blade DOF needs a blade_stations table");
        if (std::fabs(st.front().fraction) > 1e-9 || std::fabs(st.back().fraction - 1.0) > 1e-9)
            bad("blade_stations must run from fraction 0 to 1");
        double mass = 0.0;
        for (const auto &s : st) mass += s.mass_density;
        if (!(mass > 0)) bad("blade_stations: a blade DOF needs a blade with mass (all mass_density are 0)");
        static const char *const names[3] = {"blade_flap_mode1", "blade_flap_mode2", "blade_edge_mode"};
        for (int i = 0; i < 3; ++i) {
            if (!m.blade_dof[i]) continue;
            double sum = 0.0;
            for (double c : m.blade_modes[i]) sum += c;
            if (std::fabs(sum - 1.0) > 5e-3) bad(std::string(names[i]) + ": the coefficients must add up to 1 (the tip deflection)");
        }
        for (double d : m.blade_damping)
            if (d < 0) bad("blade_damping: the ratios must be >= 0");
        for (double t : m.blade_flap_tuner)
            if (!(t > 0)) bad("blade_flap_tuner: the tuners must be > 0");
    }
    if (m.yaw_bearing_mass < 0 || m.nacelle_mass < 0 || m.hub_mass < 0 || m.blade_mass < 0 || m.gravity < 0)
        bad("masses and gravity must be >= 0");
    if (m.blade_inertia < 0 || m.hub_inertia < 0 || m.generator_inertia < 0) bad("inertias must be >= 0");
    if (m.gearbox_ratio <= 0) bad("gearbox_ratio must be > 0");
    if (!(m.gearbox_efficiency > 0 && m.gearbox_efficiency <= 1)) bad("gearbox_efficiency must be in (0, 1]");
    if (!(m.generator_efficiency > 0 && m.generator_efficiency <= 1)) bad("generator_efficiency must be in (0, 1]");
    if (m.drivetrain_dof && !(m.drivetrain_stiffness > 0))
        bad("drivetrain_dof needs drivetrain_stiffness > 0");
    double length = m.tip_radius - m.hub_radius;
    if (std::fabs(m.nodes.front().span) > 1e-6 * length)
        bad("the first blade node must be at the root (span 0)");
    if (std::fabs(m.nodes.back().span - length) > 0.01 * length)
        bad("the last blade node span (" + std::to_string(m.nodes.back().span) +
            ") differs from tip_radius - hub_radius (" + std::to_string(length) + ") by more than 1 %");
    for (size_t i = 0; i < m.nodes.size(); ++i)
        if (m.nodes[i].airfoil >= static_cast<int>(m.airfoils.size()))
            bad("blade node " + std::to_string(i + 1) + " uses airfoil " +
                std::to_string(m.nodes[i].airfoil + 1) + " but only " +
                std::to_string(m.airfoils.size()) + " are given");
    for (size_t i = 0; i < m.airfoils.size(); ++i)
        if (m.airfoils[i].alpha.size() < 2) bad("airfoil " + std::to_string(i + 1) + " needs at least 2 rows");
}

}  // namespace

bool parse_model(std::string_view text, TurbineModel &m, std::string &error) {
    try {
        Lexer lx(text);
        if (lx.done() || lx.tokens().size() != 2 || lx.tokens()[0] != "orcawind-turbine")
            fail(lx.number(), "expected the header 'orcawind-turbine 1'");
        if (lx.tokens()[1] != "1") fail(lx.number(), "unsupported model format version '" + lx.tokens()[1] + "' (this libfast reads 1)");
        lx.next();

        using Setter = std::function<void(const std::string &, int, const std::string &)>;
        auto number = [](double &dst, double scale = 1.0) {
            return Setter([&dst, scale](const std::string &tok, int ln, const std::string &key) {
                dst = to_number(tok, ln, key) * scale;
            });
        };
        auto flag = [](bool &dst) {
            return Setter([&dst](const std::string &tok, int ln, const std::string &key) { dst = to_flag(tok, ln, key); });
        };
        std::map<std::string, Setter> scalars = {
            {"name", [&](const std::string &tok, int, const std::string &) { m.name = tok; }},
            {"num_blades", [&](const std::string &tok, int ln, const std::string &key) { m.num_blades = to_count(tok, ln, key, 1, 3); }},
            {"tip_radius", number(m.tip_radius)},
            {"hub_radius", number(m.hub_radius)},
            {"precone_deg", number(m.precone, kDeg)},
            {"shaft_tilt_deg", number(m.shaft_tilt, kDeg)},
            {"overhang", number(m.overhang)},
            {"twr2shft", number(m.twr2shft)},
            {"tower_length", number(m.tower_length)},
            {"air_density", number(m.air_density)},
            {"kinematic_viscosity", number(m.kinematic_viscosity)},
            {"blade_inertia", number(m.blade_inertia)},
            {"hub_inertia", number(m.hub_inertia)},
            {"gearbox_efficiency", number(m.gearbox_efficiency)},
            {"generator_efficiency", number(m.generator_efficiency)},
            {"drivetrain_stiffness", number(m.drivetrain_stiffness)},
            {"drivetrain_damping", number(m.drivetrain_damping)},
            {"drivetrain_dof", flag(m.drivetrain_dof)},
            {"spin_reaction", flag(m.spin_reaction)},
            {"generator_inertia", number(m.generator_inertia)},
            {"gearbox_ratio", number(m.gearbox_ratio)},
            {"time_step", number(m.time_step)},
            {"tip_loss", flag(m.bem.tip_loss)},
            {"hub_loss", flag(m.bem.hub_loss)},
            {"tan_ind", flag(m.bem.tan_ind)},
            {"ai_drag", flag(m.bem.ai_drag)},
            {"ti_drag", flag(m.bem.ti_drag)},
            {"skew_model", flag(m.bem.skew_model)},
            {"curvature", flag(m.bem.curvature)},
            {"skew_factor", number(m.bem.skew_factor)},
            {"dbemt_mode", [&](const std::string &tok, int ln, const std::string &key) { m.bem.dbemt_mode = to_count(tok, ln, key, 0, 2); }},
            {"tau1_const", number(m.bem.tau1_const)},
            {"tower_potential", flag(m.bem.tower_potential)},
            {"tower_shadow", flag(m.bem.tower_shadow)},
            {"ua_mode", [&](const std::string &tok, int ln, const std::string &key) { m.bem.ua_mode = to_count(tok, ln, key, 0, 6); }},
            {"ua_start_rad", number(m.bem.ua_start_rad)},
            {"ua_end_rad", number(m.bem.ua_end_rad)},
            {"speed_of_sound", number(m.bem.speed_of_sound)},
            {"tower_drag", flag(m.bem.tower_drag)},
            {"tolerance", number(m.bem.tolerance)},
            {"max_iter", [&](const std::string &tok, int ln, const std::string &key) { m.bem.max_iter = to_count(tok, ln, key, 1, 10000); }},
            {"tower_fa_dof1", flag(m.tower_dof[0])},
            {"tower_fa_dof2", flag(m.tower_dof[1])},
            {"tower_ss_dof1", flag(m.tower_dof[2])},
            {"tower_ss_dof2", flag(m.tower_dof[3])},
            {"tower_elements", [&](const std::string &tok, int ln, const std::string &key) { m.tower_elements = to_count(tok, ln, key, 1, 10000); }},
            {"blade_flap_dof1", flag(m.blade_dof[0])},
            {"blade_flap_dof2", flag(m.blade_dof[1])},
            {"blade_edge_dof", flag(m.blade_dof[2])},
            {"blade_elements", [&](const std::string &tok, int ln, const std::string &key) { m.blade_elements = to_count(tok, ln, key, 1, 10000); }},
            {"gravity", number(m.gravity)},
            {"tower_inertial_loads", flag(m.tower_inertial_loads)},
            {"yaw_bearing_mass", number(m.yaw_bearing_mass)},
            {"nacelle_mass", number(m.nacelle_mass)},
            {"nacelle_yaw_inertia", number(m.nacelle_yaw_inertia)},
            {"hub_mass", number(m.hub_mass)},
            {"hub_cm", number(m.hub_cm)},
            {"blade_mass", number(m.blade_mass)},
            {"blade_first_moment", number(m.blade_first_moment)},
            {"blade_second_moment", number(m.blade_second_moment)},
        };
        // Keys with several numbers on their line.
        std::map<std::string, std::pair<double *, int>> vectors = {
            {"tower_fa_mode1", {m.tower_modes[0].data(), 5}},
            {"tower_fa_mode2", {m.tower_modes[1].data(), 5}},
            {"tower_ss_mode1", {m.tower_modes[2].data(), 5}},
            {"tower_ss_mode2", {m.tower_modes[3].data(), 5}},
            {"tower_fa_damping", {&m.tower_damping[0], 2}},
            {"tower_ss_damping", {&m.tower_damping[2], 2}},
            {"tower_fa_tuner", {&m.tower_tuner[0], 2}},
            {"tower_ss_tuner", {&m.tower_tuner[2], 2}},
            {"nacelle_cm", {m.nacelle_cm.data(), 3}},
            {"blade_flap_mode1", {m.blade_modes[0].data(), 5}},
            {"blade_flap_mode2", {m.blade_modes[1].data(), 5}},
            {"blade_edge_mode", {m.blade_modes[2].data(), 5}},
            {"blade_damping", {m.blade_damping.data(), 3}},
            {"blade_flap_tuner", {m.blade_flap_tuner.data(), 2}},
        };

        bool seen_end = false;
        int expected_airfoils = -1;
        while (!lx.done()) {
            const auto tokens = lx.tokens();
            const std::string &key = tokens[0];
            int ln = lx.number();
            if (key == "end") {
                seen_end = true;
                lx.next();
                break;
            }
            if (key == "blade_nodes") {
                require_tokens(lx, 2, "blade_nodes");
                int count = to_count(tokens[1], ln, "blade_nodes", 2, 10000);
                lx.next();
                read_blade(lx, m, count);
            } else if (key == "tower_nodes") {
                require_tokens(lx, 2, "tower_nodes");
                const int count = to_count(tokens[1], ln, "tower_nodes", 2, 10000);
                lx.next();
                for (int i = 0; i < count; ++i) {
                    if (lx.done()) fail(lx.number(), "tower_nodes: table ends after " + std::to_string(i) + " rows");
                    require_tokens(lx, 3, "tower node (height diameter cd)");
                    const auto &t = lx.tokens();
                    const int l = lx.number();
                    TurbineModel::TowerNode node{to_number(t[0], l, "tower node height"),
                                                 to_number(t[1], l, "tower node diameter"), to_number(t[2], l, "tower node cd")};
                    if (node.diameter <= 0) fail(l, "tower node diameter: expected > 0, got '" + t[1] + "'");
                    if (!m.tower.empty() && node.height <= m.tower.back().height)
                        fail(l, "tower node height: expected increasing heights, got " + t[0]);
                    m.tower.push_back(node);
                    lx.next();
                }
            } else if (key == "tower_stations") {
                require_tokens(lx, 2, "tower_stations");
                const int count = to_count(tokens[1], ln, "tower_stations", 2, 10000);
                lx.next();
                for (int i = 0; i < count; ++i) {
                    if (lx.done()) fail(lx.number(), "tower_stations: table ends after " + std::to_string(i) + " rows");
                    require_tokens(lx, 4, "tower station (fraction mass_density fa_stiffness ss_stiffness)");
                    const auto &t = lx.tokens();
                    const int l = lx.number();
                    TurbineModel::TowerStation st{to_number(t[0], l, "tower station fraction"),
                                                  to_number(t[1], l, "tower station mass_density"),
                                                  to_number(t[2], l, "tower station fa_stiffness"),
                                                  to_number(t[3], l, "tower station ss_stiffness")};
                    if (st.mass_density < 0 || st.fa_stiffness <= 0 || st.ss_stiffness <= 0)
                        fail(l, "tower station: expected mass_density >= 0 and stiffnesses > 0");
                    if (!m.tower_stations.empty() && st.fraction <= m.tower_stations.back().fraction)
                        fail(l, "tower station fraction: expected increasing fractions, got " + t[0]);
                    m.tower_stations.push_back(st);
                    lx.next();
                }
            } else if (key == "blade_stations") {
                require_tokens(lx, 2, "blade_stations");
                const int count = to_count(tokens[1], ln, "blade_stations", 2, 10000);
                lx.next();
                for (int i = 0; i < count; ++i) {
                    if (lx.done()) fail(lx.number(), "blade_stations: table ends after " + std::to_string(i) + " rows");
                    require_tokens(lx, 5, "blade station (fraction twist_deg mass_density flap_stiffness edge_stiffness)");
                    const auto &t = lx.tokens();
                    const int l = lx.number();
                    TurbineModel::BladeStation st{to_number(t[0], l, "blade station fraction"),
                                                  to_number(t[1], l, "blade station twist_deg") * kDeg,
                                                  to_number(t[2], l, "blade station mass_density"),
                                                  to_number(t[3], l, "blade station flap_stiffness"),
                                                  to_number(t[4], l, "blade station edge_stiffness")};
                    if (st.mass_density < 0 || st.flap_stiffness <= 0 || st.edge_stiffness <= 0)
                        fail(l, "blade station: expected mass_density >= 0 and stiffnesses > 0");
                    if (!m.blade_stations.empty() && st.fraction <= m.blade_stations.back().fraction)
                        fail(l, "blade station fraction: expected increasing fractions, got " + t[0]);
                    m.blade_stations.push_back(st);
                    lx.next();
                }
            } else if (vectors.count(key)) {
                const auto &dst = vectors[key];
                require_tokens(lx, 1 + dst.second, key);
                for (int i = 0; i < dst.second; ++i) dst.first[i] = to_number(tokens[1 + i], ln, key);
                lx.next();
            } else if (key == "airfoils") {
                require_tokens(lx, 2, "airfoils");
                expected_airfoils = to_count(tokens[1], ln, "airfoils", 1, 10000);
                lx.next();
            } else if (key == "airfoil") {
                require_tokens(lx, 2, "airfoil");
                int rows = to_count(tokens[1], ln, "airfoil rows", 2, 100000);
                lx.next();
                m.airfoils.emplace_back();
                read_airfoil(lx, m.airfoils.back(), rows, static_cast<int>(m.airfoils.size()) - 1);
            } else {
                auto it = scalars.find(key);
                if (it == scalars.end()) fail(ln, "unknown key '" + key + "'");
                require_tokens(lx, 2, key);
                it->second(tokens[1], ln, key);
                lx.next();
            }
        }
        if (!seen_end) fail(lx.number(), "missing 'end' line (is the file truncated?)");
        if (!lx.done()) fail(lx.number(), "unexpected content after 'end'");
        if (expected_airfoils >= 0 && expected_airfoils != static_cast<int>(m.airfoils.size()))
            fail(lx.number(), "airfoils: announced " + std::to_string(expected_airfoils) + " tables, found " +
                                  std::to_string(m.airfoils.size()));
        check_model(m, lx.number());
        return true;
    } catch (const ParseError &e) {
        error = e.message;
        return false;
    }
}

}  // namespace lf
