// Analytic rigid bodies: shapes, mass properties, Newton-Euler integration and penalty
// contact against nodes (see analytic_rigid.hpp).
#include "occusim/fe/analytic_rigid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "occusim/fe/belt.hpp"
#include "occusim/fe/error.hpp"
#include "occusim/fe/model.hpp"
#include "occusim/fe/state.hpp"
#include "rotation.hpp"

namespace occusim::fe {

namespace {

constexpr int kHexFace[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

inline double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline void cross3(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
// y = R x and y = R^T x for row-major R.
inline void mul(const std::array<double, 9>& R, const double x[3], double y[3]) {
  for (int i = 0; i < 3; ++i) y[i] = R[size_t(3 * i)] * x[0] + R[size_t(3 * i + 1)] * x[1] + R[size_t(3 * i + 2)] * x[2];
}
inline void mul_t(const std::array<double, 9>& R, const double x[3], double y[3]) {
  for (int i = 0; i < 3; ++i) y[i] = R[size_t(i)] * x[0] + R[size_t(3 + i)] * x[1] + R[size_t(6 + i)] * x[2];
}

using detail::rotation_exp;

// omega = R I_B^-1 R^T L (zero for fixed or rotation-locked bodies).
void omega_of(const AnalyticBody& b, const std::array<double, 9>& R, const std::array<double, 3>& L, double w[3]) {
  if (b.fixed || b.fix_rotation) { w[0] = w[1] = w[2] = 0; return; }
  double Lb[3], wb[3];
  mul_t(R, L.data(), Lb);
  for (int i = 0; i < 3; ++i) wb[i] = Lb[i] / b.inertia_B[size_t(i)];
  mul(R, wb, w);
}

bool is_free(const AnalyticBody& b) { return !b.fixed && b.mass_kg > 0; }

}  // namespace

double AnalyticShape::distance(const double p[3], double n[3]) const {
  switch (kind) {
    case Kind::Plane:
      n[0] = 0; n[1] = 0; n[2] = 1;
      return p[2];
    case Kind::Sphere: {
      const double r = std::sqrt(dot3(p, p));
      if (r > 0) for (int i = 0; i < 3; ++i) n[i] = p[i] / r;
      else { n[0] = 0; n[1] = 0; n[2] = 1; }
      return r - radius_m;
    }
    case Kind::Capsule: {
      const double h = 0.5 * length_m;
      const double q[3] = {p[0], p[1], p[2] - std::clamp(p[2], -h, h)};
      const double r = std::sqrt(dot3(q, q));
      if (r > 0) for (int i = 0; i < 3; ++i) n[i] = q[i] / r;
      else { n[0] = 1; n[1] = 0; n[2] = 0; }
      return r - radius_m;
    }
    case Kind::Cylinder: {
      const double rho = std::sqrt(p[0] * p[0] + p[1] * p[1]);
      const double er[3] = {rho > 0 ? p[0] / rho : 1.0, rho > 0 ? p[1] / rho : 0.0, 0.0};
      const double dr = rho - radius_m, dz = std::fabs(p[2]) - 0.5 * length_m, sz = p[2] >= 0 ? 1.0 : -1.0;
      if (dr > 0 || dz > 0) {
        const double a = std::max(dr, 0.0), c = std::max(dz, 0.0);
        const double d = std::sqrt(a * a + c * c);
        n[0] = a * er[0] / d; n[1] = a * er[1] / d; n[2] = c * sz / d;
        return d;
      }
      if (dr > dz) { n[0] = er[0]; n[1] = er[1]; n[2] = 0; return dr; }
      n[0] = 0; n[1] = 0; n[2] = sz;
      return dz;
    }
    case Kind::Box: {
      double q[3], s[3];
      for (int i = 0; i < 3; ++i) { s[i] = p[i] >= 0 ? 1.0 : -1.0; q[i] = std::fabs(p[i]) - half_m[size_t(i)]; }
      if (q[0] > 0 || q[1] > 0 || q[2] > 0) {
        double c[3], d2 = 0;
        for (int i = 0; i < 3; ++i) { c[i] = std::max(q[i], 0.0); d2 += c[i] * c[i]; }
        const double d = std::sqrt(d2);
        for (int i = 0; i < 3; ++i) n[i] = s[i] * c[i] / d;
        return d;
      }
      int k = 0;
      if (q[1] > q[k]) k = 1;
      if (q[2] > q[k]) k = 2;
      n[0] = n[1] = n[2] = 0;
      n[k] = s[k];
      return q[k];
    }
  }
  return 0;
}

double AnalyticShape::volume_m3() const {
  const double r = radius_m;
  switch (kind) {
    case Kind::Plane: return 0;
    case Kind::Sphere: return 4.0 / 3.0 * M_PI * r * r * r;
    case Kind::Cylinder: return M_PI * r * r * length_m;
    case Kind::Capsule: return M_PI * r * r * length_m + 4.0 / 3.0 * M_PI * r * r * r;
    case Kind::Box: return 8 * half_m[0] * half_m[1] * half_m[2];
  }
  return 0;
}

double AnalyticShape::bounding_radius_m() const {
  switch (kind) {
    case Kind::Plane: return 0;
    case Kind::Sphere: return radius_m;
    case Kind::Cylinder: return std::hypot(radius_m, 0.5 * length_m);
    case Kind::Capsule: return radius_m + 0.5 * length_m;
    case Kind::Box: return std::sqrt(half_m[0] * half_m[0] + half_m[1] * half_m[1] + half_m[2] * half_m[2]);
  }
  return 0;
}

std::array<double, 3> AnalyticShape::inertia_diag(double M) const {
  const double r = radius_m, l = length_m;
  switch (kind) {
    case Kind::Plane: return {0, 0, 0};
    case Kind::Sphere: { const double I = 0.4 * M * r * r; return {I, I, I}; }
    case Kind::Cylinder: {
      const double Ix = M * (3 * r * r + l * l) / 12;
      return {Ix, Ix, 0.5 * M * r * r};
    }
    case Kind::Capsule: {  // cylinder + two hemispheres, uniform density
      const double Vc = M_PI * r * r * l, Vs = 4.0 / 3.0 * M_PI * r * r * r;
      const double mc = M * Vc / (Vc + Vs), ms = M * Vs / (Vc + Vs);
      const double Iz = 0.5 * mc * r * r + 0.4 * ms * r * r;
      const double Ix = mc * (l * l / 12 + r * r / 4) + ms * (0.4 * r * r + l * l / 4 + 3 * l * r / 8);
      return {Ix, Ix, Iz};
    }
    case Kind::Box: {
      const double a = half_m[0], b = half_m[1], c = half_m[2];
      return {M * (b * b + c * c) / 3, M * (a * a + c * c) / 3, M * (a * a + b * b) / 3};
    }
  }
  return {0, 0, 0};
}

void build_analytic_bodies(Model& m) {
  const std::vector<double> bdt = belt_node_dt(m);
  for (size_t bi = 0; bi < m.analytic_bodies.size(); ++bi) {
    AnalyticBody& b = m.analytic_bodies[bi];
    const std::string what = "analytic rigid body '" + b.name + "'";
    AnalyticShape& sh = b.shape;
    auto pos = [&](double v, const char* name) {
      if (!(v > 0) || !std::isfinite(v)) throw InputError(what + ": " + name + " must be > 0 m");
    };
    switch (sh.kind) {
      case AnalyticShape::Kind::Plane: break;
      case AnalyticShape::Kind::Sphere: pos(sh.radius_m, "radius"); break;
      case AnalyticShape::Kind::Cylinder:
      case AnalyticShape::Kind::Capsule:
        pos(sh.radius_m, "radius");
        if (sh.kind == AnalyticShape::Kind::Cylinder) pos(sh.length_m, "length");
        else if (!(sh.length_m >= 0)) throw InputError(what + ": length must be >= 0 m");
        break;
      case AnalyticShape::Kind::Box:
        for (double h : sh.half_m) pos(h, "each half extent");
        break;
    }
    // Orientation: body z = axis, body x = x_axis hint made orthogonal.
    double ez[3] = {b.axis[0], b.axis[1], b.axis[2]};
    const double nz = std::sqrt(dot3(ez, ez));
    if (!(nz > 0) || !std::isfinite(nz)) throw InputError(what + ": axis must be a non-zero vector");
    for (double& c : ez) c /= nz;
    double ex[3] = {b.x_axis[0], b.x_axis[1], b.x_axis[2]};
    double pr = dot3(ex, ez);
    for (int i = 0; i < 3; ++i) ex[i] -= pr * ez[i];
    if (!(std::sqrt(dot3(ex, ex)) > 1e-9)) {  // any perpendicular
      const double t[3] = {std::fabs(ez[0]) < 0.9 ? 1.0 : 0.0, std::fabs(ez[0]) < 0.9 ? 0.0 : 1.0, 0.0};
      pr = dot3(t, ez);
      for (int i = 0; i < 3; ++i) ex[i] = t[i] - pr * ez[i];
    }
    const double nx = std::sqrt(dot3(ex, ex));
    for (double& c : ex) c /= nx;
    double ey[3];
    cross3(ez, ex, ey);
    for (int i = 0; i < 3; ++i) {
      b.R0[size_t(3 * i)] = ex[i];
      b.R0[size_t(3 * i + 1)] = ey[i];
      b.R0[size_t(3 * i + 2)] = ez[i];
    }
    // Motion and mass properties.
    for (int d = 0; d < 3; ++d) b.free_dof[d] = !b.fixed;
    for (auto& v : b.velocity) {
      if (v.dof < 0 || v.dof > 2) throw InputError(what + ": prescribed velocity dof must be x, y or z");
      v.history.name = what + " velocity";
      v.history.validate();
      b.free_dof[v.dof] = false;
    }
    for (auto& f : b.force) {
      if (f.dof < 0 || f.dof > 2) throw InputError(what + ": force dof must be x, y or z");
      f.history.name = what + " force";
      f.history.validate();
    }
    const bool needs_mass = !b.fixed && (b.free_dof[0] || b.free_dof[1] || b.free_dof[2] || !b.fix_rotation);
    if (!(b.mass_kg >= 0) || !std::isfinite(b.mass_kg)) throw InputError(what + ": mass must be >= 0 kg");
    if (needs_mass && !(b.mass_kg > 0))
      throw InputError(what + ": mass must be > 0 kg (or fix the body / prescribe every dof and fix_rotation)");
    b.inertia_B = {0, 0, 0};
    if (!b.fixed && !b.fix_rotation) {
      const bool given = b.inertia_kgm2[0] != 0 || b.inertia_kgm2[1] != 0 || b.inertia_kgm2[2] != 0;
      b.inertia_B = given ? b.inertia_kgm2 : sh.inertia_diag(b.mass_kg);
      for (double I : b.inertia_B)
        if (!(I > 0) || !std::isfinite(I))
          throw InputError(what + ": inertia must be > 0 kg m^2 (give inertia_kgm2 or set fix_rotation)");
    }
    // Contact slaves.
    if (!(b.mu_static >= 0) || !(b.mu_dynamic >= 0) || !(b.decay >= 0) || !std::isfinite(b.mu_static + b.mu_dynamic + b.decay))
      throw InputError(what + ": friction coefficients and decay must be >= 0");
    if (!(b.penalty_scale > 0) || !std::isfinite(b.penalty_scale)) throw InputError(what + ": penalty scale must be > 0");
    if (!(b.damping_ratio >= 0 && b.damping_ratio <= 1)) throw InputError(what + ": damping ratio must be in [0, 1]");
    if (!(b.soft_scale >= 0 && b.soft_scale <= 0.5)) throw InputError(what + ": soft_scale must be in [0, 0.5]");
    if (b.soft_scale > 0 && is_free(b))
      throw InputError(what + ": soft_scale needs a fixed or prescribed body (a free body's own contact frequency would bound it)");
    std::map<int32_t, double> k_of;  // slave node -> penalty stiffness before the cap
    std::vector<double> node_dt = bdt;
    for (int32_t e = 0; e < m.num_elements(); ++e) {
      const Material& mat = m.materials[size_t(m.parts[size_t(m.element_part[size_t(e)])].material)];
      const double dte = std::cbrt(m.V0[size_t(e)]) / std::sqrt(mat.wave_modulus0 / mat.density);
      for (int a = 0; a < 8; ++a) {
        double& d = node_dt[size_t(m.conn[size_t(e) * 8 + size_t(a)])];
        d = std::min(d, dte);
      }
    }
    // Shell nodes: stable dt = shortest side / plate wave speed sqrt(E / (rho (1 - nu^2))).
    for (int32_t si = 0; si < m.num_shells(); ++si) {
      const Material& mat = m.materials[size_t(m.parts[size_t(m.shell_part[size_t(si)])].material)];
      const double c = std::sqrt(mat.youngs / (mat.density * (1 - mat.poisson * mat.poisson)));
      double lmin = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 4; ++a) {
        const size_t n0 = size_t(m.shell_conn[size_t(si) * 4 + size_t(a)]), n1 = size_t(m.shell_conn[size_t(si) * 4 + size_t((a + 1) % 4)]);
        double d2 = 0;
        for (int i = 0; i < 3; ++i) d2 += (m.X[n1 * 3 + size_t(i)] - m.X[n0 * 3 + size_t(i)]) * (m.X[n1 * 3 + size_t(i)] - m.X[n0 * 3 + size_t(i)]);
        lmin = std::min(lmin, std::sqrt(d2));
      }
      for (int a = 0; a < 4; ++a) {
        double& d = node_dt[size_t(m.shell_conn[size_t(si) * 4 + size_t(a)])];
        d = std::min(d, lmin / c);
      }
    }
    for (int p : b.contact_parts) {
      if (p < 0 || p >= int(m.parts.size())) throw InputError(what + ": contact names an unknown part");
      const Part& part = m.parts[size_t(p)];
      if (part.num_shells > 0) {  // shell part: all its nodes, stiffness from the cap
        for (int32_t si = part.first_shell; si < part.first_shell + part.num_shells; ++si)
          for (int a = 0; a < 4; ++a) k_of.emplace(m.shell_conn[size_t(si) * 4 + size_t(a)], std::numeric_limits<double>::infinity());
        continue;
      }
      if (part.num_elements == 0)
        throw InputError(what + ": contact part '" + part.name + "' has no elements (empty part)");
      std::map<std::array<int32_t, 4>, std::pair<int, int32_t>> faces;  // sorted nodes -> (count, element*8+face)
      for (int32_t e = part.first_element; e < part.first_element + part.num_elements; ++e)
        for (int f = 0; f < 6; ++f) {
          std::array<int32_t, 4> key;
          for (int a = 0; a < 4; ++a) key[size_t(a)] = m.conn[size_t(e) * 8 + size_t(kHexFace[f][a])];
          std::sort(key.begin(), key.end());
          auto& c = faces[key];
          ++c.first;
          c.second = e * 8 + f;
        }
      const double Kb = [&] {
        const Material& mat = m.materials[size_t(part.material)];
        const double K = mat.wave_modulus0 - 4.0 / 3.0 * mat.mu;
        return K > 0 ? K : mat.wave_modulus0;
      }();
      for (const auto& [key, c] : faces) {
        if (c.first != 1) continue;
        const int32_t e = c.second / 8, f = c.second % 8;
        double q[4][3];
        for (int a = 0; a < 4; ++a)
          for (int i = 0; i < 3; ++i) q[a][i] = m.X[size_t(m.conn[size_t(e) * 8 + size_t(kHexFace[f][a])]) * 3 + size_t(i)];
        const double d1[3] = {q[2][0] - q[0][0], q[2][1] - q[0][1], q[2][2] - q[0][2]};
        const double d2[3] = {q[3][0] - q[1][0], q[3][1] - q[1][1], q[3][2] - q[1][2]};
        double an[3];
        cross3(d1, d2, an);
        const double A = 0.5 * std::sqrt(dot3(an, an));
        const double k = b.penalty_scale * Kb * A * A / m.V0[size_t(e)];
        for (int a = 0; a < 4; ++a) {
          const int32_t n = m.conn[size_t(e) * 8 + size_t(kHexFace[f][a])];
          auto it = k_of.find(n);
          if (it == k_of.end()) k_of[n] = k;
          else it->second = std::min(it->second, k);
        }
      }
    }
    if (b.contact_node_set >= 0) {
      if (b.contact_node_set >= int(m.node_sets.size())) throw InputError(what + ": unknown contact node set");
      const NodeSet& ns = m.node_sets[size_t(b.contact_node_set)];
      if (ns.nodes.empty()) throw InputError(what + ": contact node set '" + ns.name + "' is empty");
      for (int32_t n : ns.nodes) k_of.emplace(n, std::numeric_limits<double>::infinity());  // cap decides
    }
    // Stability cap k <= c m / dt_n^2: with dt = s dt_n (s = Controls::dt_safety) the element
    // part gives omega dt <= 2 s; the spring adds k / m, so (omega dt)^2 <= 4 s^2 + c s^2 <= 1.91^2
    // for c = (1.91^2 - 4 s^2) / s^2 (0.50 at s = 0.9, 6.1 at s = 0.6), floored at contact.cpp's 0.125.
    const double sf = m.controls.dt_safety;
    const double c_cap = std::max(0.125, (1.91 * 1.91 - 4 * sf * sf) / (sf * sf));
    b.slaves.clear();
    b.slave_k.clear();
    b.slave_dt_s.clear();
    double ksum = 0, dt_min = std::numeric_limits<double>::infinity();
    for (const auto& [n, k] : k_of) {
      const double dtn = node_dt[size_t(n)];
      if (!std::isfinite(dtn))
        throw InputError(what + ": contact node " + std::to_string(m.node_id[size_t(n)]) +
                         " belongs to no hexahedron, shell or belt (no stiffness to derive the penalty from)");
      const double cap = c_cap * m.mass[size_t(n)] / (dtn * dtn);
      b.slaves.push_back(n);
      b.slave_k.push_back(std::min(k, cap));
      b.slave_dt_s.push_back(dtn);
      ksum += b.slave_k.back();
      dt_min = std::min(dt_min, dtn);
    }
    // Free body: its own contact frequency must not limit the step either.
    if (is_free(b) && ksum > 0) {
      const double rho = sh.bounding_radius_m();
      double inv = 1.0 / b.mass_kg;
      if (!b.fix_rotation) inv += rho * rho / std::min({b.inertia_B[0], b.inertia_B[1], b.inertia_B[2]});
      const double lim = c_cap / (dt_min * dt_min);
      if (ksum * inv > lim)
        for (double& k : b.slave_k) k *= lim / (ksum * inv);
    }
  }
}

std::vector<AnalyticBodyState> analytic_initial_states(const Model& m) {
  std::vector<AnalyticBodyState> out;
  for (const AnalyticBody& b : m.analytic_bodies) {
    AnalyticBodyState st;
    st.x_c = b.position_m;
    st.R = b.R0;
    if (!b.fixed) {
      st.v_c = b.v0_mps;
      if (!b.fix_rotation) {
        double wb[3], Lb[3];
        mul_t(b.R0, b.w0_radps.data(), wb);
        for (int i = 0; i < 3; ++i) Lb[i] = b.inertia_B[size_t(i)] * wb[i];
        mul(b.R0, Lb, st.L.data());
        st.w_radps = b.w0_radps;
      }
    }
    st.friction.assign(b.slaves.size() * 3, 0.0);
    st.f_node.assign(b.slaves.size() * 3, 0.0);
    out.push_back(std::move(st));
  }
  return out;
}

void analytic_integrate(const Model& m, const std::vector<AnalyticBodyState>& cur, std::vector<AnalyticBodyState>& next,
                        double t, double dt, double dt_avg, double* w_ext) {
  next = cur;
  const double h = dt_avg > 0 ? dt_avg : 0.5 * dt;
  double body[3] = {m.gravity_mps2[0], m.gravity_mps2[1], m.gravity_mps2[2]};
  for (const auto& ba : m.base_accel) body[ba.dof] -= ba.scale * ba.history.eval(t);
  for (size_t bi = 0; bi < m.analytic_bodies.size(); ++bi) {
    const AnalyticBody& b = m.analytic_bodies[bi];
    const AnalyticBodyState& s0 = cur[bi];
    AnalyticBodyState& s1 = next[bi];
    if (b.fixed) { s1.v_c = {0, 0, 0}; s1.L = {0, 0, 0}; s1.w_radps = {0, 0, 0}; continue; }
    double Fa[3] = {0, 0, 0};
    for (const auto& f : b.force) Fa[f.dof] += f.scale * f.history.eval(t);
    for (int d = 0; d < 3; ++d) Fa[d] += b.mass_kg * body[d];
    double vnew[3];
    for (int d = 0; d < 3; ++d) {
      const double F = Fa[d] - s0.force_N[size_t(d)];  // the reaction of the nodes on the body
      vnew[d] = b.mass_kg > 0 ? s0.v_c[size_t(d)] + h * F / b.mass_kg : s0.v_c[size_t(d)];
    }
    for (const auto& pv : b.velocity) vnew[pv.dof] = pv.scale * pv.history.eval(t + 0.5 * dt);
    for (int d = 0; d < 3; ++d) {
      const double vo = s0.v_c[size_t(d)];
      const double F = Fa[d] - s0.force_N[size_t(d)];
      // Work of the applied force, and of the reaction that holds a prescribed dof on its history.
      const double R = b.free_dof[d] ? 0.0 : (dt_avg > 0 ? b.mass_kg * (vnew[d] - vo) / dt_avg : 0.0) - F;
      if (dt_avg > 0) *w_ext += (Fa[d] + R) * 0.5 * (vo + vnew[d]) * dt_avg;
      s1.v_c[size_t(d)] = vnew[d];
      s1.x_c[size_t(d)] = s0.x_c[size_t(d)] + dt * vnew[d];
      s1.applied_N[size_t(d)] = Fa[d];
    }
    if (!b.fix_rotation) {
      for (int d = 0; d < 3; ++d) s1.L[size_t(d)] = s0.L[size_t(d)] + h * s0.torque_Nm[size_t(d)];
      double w[3];
      omega_of(b, s0.R, s1.L, w);
      const double wdt[3] = {w[0] * dt, w[1] * dt, w[2] * dt};
      const auto dR = rotation_exp(wdt);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          s1.R[size_t(3 * i + j)] = dR[size_t(3 * i)] * s0.R[size_t(j)] + dR[size_t(3 * i + 1)] * s0.R[size_t(3 + j)] +
                                    dR[size_t(3 * i + 2)] * s0.R[size_t(6 + j)];
      s1.w_radps = {w[0], w[1], w[2]};
    }
  }
}

double analytic_contact(const Model& m, std::vector<AnalyticBodyState>& bodies, const double* x, const double* v,
                        double dt, double* f, const double* x_old, const std::vector<AnalyticBodyState>* bodies_old) {
  double de = 0;
  for (size_t bi = 0; bi < m.analytic_bodies.size(); ++bi) {
    const AnalyticBody& b = m.analytic_bodies[bi];
    AnalyticBodyState& st = bodies[bi];
    const bool friction = b.mu_static > 0 || b.mu_dynamic > 0;
    double Fb[3] = {0, 0, 0}, Tb[3] = {0, 0, 0};
    std::vector<double> f_old;
    if (x_old) f_old = st.f_node;
    st.active = 0;
    for (size_t si = 0; si < b.slaves.size(); ++si) {
      const size_t n = size_t(b.slaves[si]);
      double* fn_out = &st.f_node[si * 3];
      double* ft = &st.friction[si * 3];
      double r[3], pb[3], nb[3];
      for (int i = 0; i < 3; ++i) r[i] = x[n * 3 + size_t(i)] - st.x_c[size_t(i)];
      mul_t(st.R, r, pb);
      const double phi = b.shape.distance(pb, nb);
      if (!(phi < 0)) {
        fn_out[0] = fn_out[1] = fn_out[2] = 0;
        ft[0] = ft[1] = ft[2] = 0;
        continue;
      }
      ++st.active;
      double nw[3];
      mul(st.R, nb, nw);
      double k = b.slave_k[si];
      if (b.soft_scale > 0 && dt > 0) {
        const double r_dt = dt / b.slave_dt_s[si];  // soft_floor.hpp's margin, in terms of the slave's dt
        k = std::max(k, b.soft_scale * m.mass[n] * (1 - r_dt * r_dt) / (dt * dt));
      }
      double fn = -k * phi;
      // Contact point on the surface and its velocity.
      double rc[3], wxr[3], vrel[3];
      for (int i = 0; i < 3; ++i) rc[i] = r[i] - phi * nw[i];
      cross3(st.w_radps.data(), rc, wxr);
      for (int i = 0; i < 3; ++i) vrel[i] = v[n * 3 + size_t(i)] - st.v_c[size_t(i)] - wxr[i];
      const double vn = dot3(vrel, nw);
      if (b.damping_ratio > 0 && vn < 0) fn += -2 * b.damping_ratio * std::sqrt(k * m.mass[n]) * vn;
      double force[3] = {fn * nw[0], fn * nw[1], fn * nw[2]};
      if (friction) {
        double vt[3], tt[3];
        for (int i = 0; i < 3; ++i) vt[i] = vrel[i] - vn * nw[i];
        const double tn = ft[0] * nw[0] + ft[1] * nw[1] + ft[2] * nw[2];
        for (int i = 0; i < 3; ++i) tt[i] = ft[i] - tn * nw[i] - k * dt * vt[i];
        const double speed = std::sqrt(dot3(vt, vt));
        const double mu = b.mu_dynamic + (b.mu_static - b.mu_dynamic) * std::exp(-b.decay * speed);
        const double tl = std::sqrt(dot3(tt, tt)), lim = mu * fn;
        if (tl > lim && tl > 0)
          for (double& c : tt) c *= lim / tl;
        for (int i = 0; i < 3; ++i) { ft[i] = tt[i]; force[i] += tt[i]; }
      }
      double tq[3];
      cross3(rc, force, tq);
      for (int i = 0; i < 3; ++i) {
        f[n * 3 + size_t(i)] += force[i];
        fn_out[i] = force[i];
        Fb[i] += force[i];
        Tb[i] -= tq[i];
      }
    }
    for (int i = 0; i < 3; ++i) { st.force_N[size_t(i)] = Fb[i]; st.torque_Nm[size_t(i)] = Tb[i]; }
    if (x_old && bodies_old) {
      const AnalyticBodyState& so = (*bodies_old)[bi];
      double de_b = 0;
      for (size_t si = 0; si < b.slaves.size(); ++si) {
        const size_t n = size_t(b.slaves[si]);
        for (int i = 0; i < 3; ++i)
          de_b -= 0.5 * (f_old[si * 3 + size_t(i)] + st.f_node[si * 3 + size_t(i)]) * (x[n * 3 + size_t(i)] - x_old[n * 3 + size_t(i)]);
      }
      // The body feels -F (and the torque Tb): its work over the step.
      for (int i = 0; i < 3; ++i) {
        de_b += 0.5 * (so.force_N[size_t(i)] + st.force_N[size_t(i)]) * (st.x_c[size_t(i)] - so.x_c[size_t(i)]);
        de_b -= 0.5 * (so.torque_Nm[size_t(i)] + st.torque_Nm[size_t(i)]) * st.w_radps[size_t(i)] * dt;
      }
      st.contact_energy_J = so.contact_energy_J + de_b;
      de += de_b;
    }
  }
  return de;
}

double analytic_kinetic_energy(const Model& m, const std::vector<AnalyticBodyState>& bodies, double) {
  double ke = 0;
  for (size_t bi = 0; bi < m.analytic_bodies.size(); ++bi) {
    const AnalyticBody& b = m.analytic_bodies[bi];
    if (b.fixed) continue;
    const AnalyticBodyState& st = bodies[bi];
    ke += 0.5 * b.mass_kg * dot3(st.v_c.data(), st.v_c.data());
    if (!b.fix_rotation) ke += 0.5 * dot3(st.w_radps.data(), st.L.data());
  }
  return ke;
}

}  // namespace occusim::fe
