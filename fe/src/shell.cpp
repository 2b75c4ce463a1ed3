// Belytschko-Tsay shells: model building (validation, colouring, masses, rotational dofs), the
// element pass and the follower pressure load. Formulation in shell.hpp.
#include "occusim/fe/shell.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <unordered_map>

#include "occusim/fe/error.hpp"

namespace occusim::fe {

void shell_thickness_rule(int nip, bool lobatto, double* zeta, double* weight) {
  constexpr double kPi = 3.14159265358979323846;
  if (nip < 1 || nip > 10 || (lobatto && nip < 2))
    throw InputError("shell through-thickness rule: " + std::to_string(nip) +
                     " points (Gauss: 1..10, Lobatto: 2..10)");
  // Legendre P_n and P_{n-1} at x.
  auto legendre = [](int n, double x, double* pn, double* pn1) {
    double p0 = 1.0, p1 = x;
    if (n == 0) { *pn = 1.0; *pn1 = 0.0; return; }
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1; p1 = p2;
    }
    *pn = p1; *pn1 = p0;
  };
  if (!lobatto) {
    const int n = nip;
    for (int i = 0; i < n; ++i) {
      double x = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double pn, pn1;
        legendre(n, x, &pn, &pn1);
        dp = n * (x * pn - pn1) / (x * x - 1.0);
        const double dx = pn / dp;
        x -= dx;
        if (std::fabs(dx) < 1e-16) break;
      }
      double pn, pn1;
      legendre(n, x, &pn, &pn1);
      dp = n * (x * pn - pn1) / (x * x - 1.0);
      zeta[n - 1 - i] = x;
      weight[n - 1 - i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
    if (n == 1) { zeta[0] = 0.0; weight[0] = 2.0; }
    return;
  }
  // Lobatto: +-1 and the roots of P'_N, N = nip - 1; weights 2 / (N (N+1) P_N(x)^2).
  const int N = nip - 1;
  zeta[0] = -1.0; zeta[nip - 1] = 1.0;
  weight[0] = weight[nip - 1] = 2.0 / (N * (N + 1.0));
  for (int i = 1; i < N; ++i) {
    double x = -std::cos(kPi * i / N);
    for (int it = 0; it < 100; ++it) {
      double pn, pn1;
      legendre(N, x, &pn, &pn1);
      const double dp = N * (x * pn - pn1) / (x * x - 1.0);            // P'_N
      const double ddp = (2.0 * x * dp - N * (N + 1.0) * pn) / (1.0 - x * x);  // P''_N
      const double dx = dp / ddp;
      x -= dx;
      if (std::fabs(dx) < 1e-16) break;
    }
    double pn, pn1;
    legendre(N, x, &pn, &pn1);
    zeta[i] = x;
    weight[i] = 2.0 / (N * (N + 1.0) * pn * pn);
  }
}

namespace {
inline void cross(const double* a, const double* b, double* c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
inline double dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

int part_ips(const Part& p) { return p.shell_membrane ? 1 : p.shell_nip; }
}  // namespace

double shell_quad_area_m2(const double X[4][3], double* n) {
  double d31[3], d42[3], nn[3];
  for (int i = 0; i < 3; ++i) { d31[i] = X[2][i] - X[0][i]; d42[i] = X[3][i] - X[1][i]; }
  cross(d31, d42, nn);
  if (n) for (int i = 0; i < 3; ++i) n[i] = nn[i];
  return 0.5 * std::sqrt(dot(nn, nn));
}

void ModelBuilder::build_shells() {
  Model& m = m_;
  for (auto& p : m.parts) {
    p.first_shell = 0; p.num_shells = 0; p.shell_colour_start.clear();
    if (!p.is_shell()) continue;
    const std::string what = "shell part '" + p.name + "'";
    if (!(p.shell_thickness_m > 0) || !std::isfinite(p.shell_thickness_m))
      throw InputError(what + ": thickness must be > 0 m");
    if (p.shell_nip < 1 || p.shell_nip > 10) throw InputError(what + ": integration points must be 1..10");
    if (p.shell_lobatto && p.shell_nip < 2 && !p.shell_membrane)
      throw InputError(what + ": Lobatto rule needs at least 2 integration points");
    if (p.shell_membrane) { p.shell_zeta[0] = 0.0; p.shell_weight[0] = 2.0; }
    else shell_thickness_rule(p.shell_nip, p.shell_lobatto, p.shell_zeta.data(), p.shell_weight.data());
    const Material& mat = m.materials[size_t(p.material)];
    if (mat.kind != MaterialKind::LinearElastic && mat.kind != MaterialKind::ElasticPlastic)
      throw InputError(what + ": material '" + mat.name + "' is " + to_string(mat.kind) +
                       "; shells support linear_elastic and elastic_plastic only");
  }
  if (shells_.empty()) return;
  const int32_t nn = m.num_nodes();
  std::vector<int32_t> idx(shells_.size() * 4);
  for (size_t s = 0; s < shells_.size(); ++s) {
    const RawShell& r = shells_[s];
    const std::string where = "shell " + std::to_string(r.id);
    if (r.part < 0 || r.part >= int(m.parts.size())) throw InputError(where + ": unknown part");
    const Part& p = m.parts[size_t(r.part)];
    if (!p.is_shell())
      throw InputError(where + ": part '" + p.name +
                       "' has no shell thickness (zero thickness, or a hexahedron part: a part holds one kind)");
    for (int a = 0; a < 4; ++a) {
      auto it = node_ids_.find(r.nodes[size_t(a)]);
      if (it == node_ids_.end())
        throw InputError(where + " (part '" + p.name + "'): unknown node id " + std::to_string(r.nodes[size_t(a)]));
      for (int b = 0; b < a; ++b)
        if (r.nodes[size_t(b)] == r.nodes[size_t(a)])
          throw InputError(where + " (part '" + p.name + "'): node " + std::to_string(r.nodes[size_t(a)]) +
                           " appears twice (degenerate quadrilateral; triangles are not supported)");
      idx[s * 4 + size_t(a)] = it->second;
    }
  }
  // Colour greedily (no two shells of a colour share a node), then sort by part, colour.
  std::vector<int> colour(shells_.size(), 0);
  {
    std::vector<uint64_t> used(size_t(nn), 0);
    for (size_t s = 0; s < shells_.size(); ++s) {
      uint64_t taken = 0;
      for (int a = 0; a < 4; ++a) taken |= used[size_t(idx[s * 4 + size_t(a)])];
      int c = 0;
      while (c < 64 && (taken >> c & 1u)) ++c;
      if (c == 64) throw InputError("shell " + std::to_string(shells_[s].id) + ": more than 64 shells meet at one of its nodes");
      colour[s] = c;
      for (int a = 0; a < 4; ++a) used[size_t(idx[s * 4 + size_t(a)])] |= uint64_t(1) << c;
    }
  }
  std::vector<size_t> order(shells_.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return shells_[a].part != shells_[b].part ? shells_[a].part < shells_[b].part : colour[a] < colour[b];
  });
  const int32_t ns = int32_t(shells_.size());
  m.shell_conn.resize(size_t(ns) * 4);
  m.shell_id.resize(size_t(ns));
  m.shell_part.resize(size_t(ns));
  m.shell_area0.resize(size_t(ns));
  m.shell_rconn.assign(size_t(ns) * 4, -1);
  m.shell_ip_first.assign(size_t(ns) + 1, 0);
  bool any_bending = false;
  for (const auto& p : m.parts) any_bending |= p.is_shell() && !p.shell_membrane;
  if (any_bending) m.rot_slot.assign(size_t(nn), -1);
  for (int32_t s = 0; s < ns; ++s) {
    const size_t r = order[size_t(s)];
    const RawShell& raw = shells_[r];
    Part& p = m.parts[size_t(raw.part)];
    const Material& mat = m.materials[size_t(p.material)];
    if (p.num_shells == 0) p.first_shell = s;
    while (int(p.shell_colour_start.size()) <= colour[r]) p.shell_colour_start.push_back(s);
    ++p.num_shells;
    m.shell_id[size_t(s)] = raw.id;
    m.shell_part[size_t(s)] = raw.part;
    double X[4][3];
    for (int a = 0; a < 4; ++a) {
      m.shell_conn[size_t(s) * 4 + size_t(a)] = idx[r * 4 + size_t(a)];
      for (int i = 0; i < 3; ++i) X[a][i] = m.X[size_t(idx[r * 4 + size_t(a)]) * 3 + size_t(i)];
    }
    // Area and convexity: every corner turns the same way about the normal of the diagonals.
    double n[3];
    const double A = shell_quad_area_m2(X, n);
    double lmax = 0;
    bool convex = A > 0 && std::isfinite(A);
    for (int a = 0; a < 4 && convex; ++a) {
      const double* xa = X[a];
      const double* xb = X[(a + 1) % 4];
      const double* xp = X[(a + 3) % 4];
      double e1[3], e0[3], c[3];
      for (int i = 0; i < 3; ++i) { e1[i] = xb[i] - xa[i]; e0[i] = xa[i] - xp[i]; }
      lmax = std::max(lmax, std::sqrt(dot(e1, e1)));
      cross(e0, e1, c);
      if (!(dot(c, n) > 1e-12 * A * 2 * A)) convex = false;
    }
    if (!convex)
      throw InputError("shell " + std::to_string(raw.id) + " (part '" + p.name +
                       "') is degenerate or non-convex (zero area or a corner angle >= 180 degrees)");
    m.shell_area0[size_t(s)] = A;
    const double t = p.shell_thickness_m;
    const double mn = mat.density * t * A / 4.0;
    for (int a = 0; a < 4; ++a) m.mass[size_t(m.shell_conn[size_t(s) * 4 + size_t(a)])] += mn;
    if (!p.shell_membrane) {
      for (int a = 0; a < 4; ++a) {
        const int32_t node = m.shell_conn[size_t(s) * 4 + size_t(a)];
        int32_t& slot = m.rot_slot[size_t(node)];
        if (slot < 0) {
          slot = int32_t(m.rot_node.size());
          m.rot_node.push_back(node);
          m.rot_inertia.push_back(0.0);
        }
        m.shell_rconn[size_t(s) * 4 + size_t(a)] = slot;
        m.rot_inertia[size_t(slot)] += mn * (A + 0.25 * t * t);  // shell.hpp: rotations never control dt
      }
    }
    m.shell_ip_first[size_t(s) + 1] = m.shell_ip_first[size_t(s)] + part_ips(p);
  }
  for (auto& p : m.parts)
    if (p.is_shell()) p.shell_colour_start.push_back(p.first_shell + p.num_shells);
}

namespace shell {

double von_mises(const double* s5) {
  const double sx = s5[0], sy = s5[1], txy = s5[2], tyz = s5[3], tzx = s5[4];
  return std::sqrt(std::max(0.0, sx * sx - sx * sy + sy * sy + 3.0 * (txy * txy + tyz * tyz + tzx * tzx)));
}

namespace {

// Plane-stress J2 return (Simo & Taylor 1986; Simo & Hughes, Computational Inelasticity, 3.4)
// at one point: q = trial (xx, yy, xy, yz, zx), returned in place; eps_p updated. With the
// flow rule dot(eps_p) = gamma P sigma (P the plane-stress von Mises projection, transverse
// shears included with weight 3 as in sigma_vm), the closest-point return is diagonal in
// (sxx + syy, sxx - syy, sxy, syz, szx): factors 1 / (1 + E dg / (3 (1 - nu))), 1 / (1 + 2 G dg)
// (twice), 1 / (1 + 2 k G dg) (transverse, k = 5/6). The scalar consistency condition
// sigma_vm(dg) = sigma_y(eps_p + 2/3 dg sigma_vm(dg)) is strictly decreasing in dg: solved by
// safeguarded secant/bisection to 1e-10 relative. Returns false when the point stays elastic.
bool plane_stress_return(const Material& mat, double* q, double* eps_p) {
  const double vm_tr = von_mises(q);
  const double sy0 = mat.hardening.eval(*eps_p);
  if (!(vm_tr > sy0 * (1 + 1e-12))) return false;
  const double E = mat.youngs, nu = mat.poisson, G = mat.mu, ks = 5.0 / 6.0;
  const double a_tr = 0.5 * (q[0] + q[1]), b_tr = 0.5 * (q[0] - q[1]);
  auto stress_at = [&](double dg, double* out) {
    const double f1 = 1.0 / (1.0 + E * dg / (3.0 * (1.0 - nu))), f2 = 1.0 / (1.0 + 2.0 * G * dg);
    const double f3 = 1.0 / (1.0 + 2.0 * ks * G * dg);
    const double a = f1 * a_tr, b = f2 * b_tr;
    out[0] = a + b; out[1] = a - b; out[2] = f2 * q[2]; out[3] = f3 * q[3]; out[4] = f3 * q[4];
  };
  auto g = [&](double dg, double* out) {
    stress_at(dg, out);
    const double vm = von_mises(out);
    return vm - mat.hardening.eval(*eps_p + 2.0 / 3.0 * dg * vm);
  };
  double tmp[5];
  // Bracket: g(0) > 0; g(dg_hi) < 0 with dg_hi from perfect plasticity at the current yield
  // stress scaled down (the softest return), doubled until the sign changes.
  double lo = 0, g_lo = vm_tr - sy0;
  double hi = 1.5 * (vm_tr - sy0) / (2.0 * G * std::max(sy0, 1e-30 * E)) + 1e-300, g_hi = g(hi, tmp);
  for (int k = 0; k < 200 && g_hi > 0; ++k) { lo = hi; g_lo = g_hi; hi *= 2; g_hi = g(hi, tmp); }
  double dg = hi;
  for (int it = 0; it < 100; ++it) {
    dg = lo - g_lo * (hi - lo) / (g_hi - g_lo);  // secant (regula falsi, Illinois)
    if (!(dg > lo && dg < hi)) dg = 0.5 * (lo + hi);
    const double gd = g(dg, tmp);
    if (std::fabs(gd) <= 1e-10 * sy0 || (hi - lo) <= 1e-14 * hi) break;
    if (gd > 0) { lo = dg; g_lo = gd; g_hi *= 0.5; }
    else { hi = dg; g_hi = gd; g_lo *= 0.5; }
  }
  stress_at(dg, q);
  *eps_p += 2.0 / 3.0 * dg * von_mises(q);
  return true;
}

// Belytschko-Leviathan (1994) projection P onto the complement of the element's rigid rotations,
// applied to a membrane shell's nodal velocities before the rates and to its nodal forces after
// (f = P f_local: the internal power f . v equals the stress power, so the energy stays
// consistent). For a 4-vector field F: F_a -= c x r_a with J c = sum r_a x F_a, r_a = X_a - xc,
// J = sum (|r_a|^2 I - r_a r_a^T). On velocities it removes the rigid rotation, which a warped
// quad's projected plane would turn into spurious strain rate; on forces, the net moment that
// in-plane forces at nodes off the mean plane carry (sum F and the power in any rigid motion are
// then zero: the shell conserves angular momentum). A flat quad is unchanged.
// The geometry (r_a and J^-1) depends only on the element's nodes, so it is built once per
// element and applied to both fields.
struct RigidRotationProjector {
  double r[4][3];
  double inv[3][3];
  bool ok = false;  // built, with J invertible (any non-degenerate quad)
  void build(const double X[4][3], const double xc[3]) {
    double J[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (int a = 0; a < 4; ++a) {
      for (int i = 0; i < 3; ++i) r[a][i] = X[a][i] - xc[i];
      const double rr = dot(r[a], r[a]);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) J[i][j] += (i == j ? rr : 0.0) - r[a][i] * r[a][j];
    }
    const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                       J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
    ok = det > 0;
    if (!ok) return;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
        inv[i][j] = (J[i1][j1] * J[i2][j2] - J[i1][j2] * J[i2][j1]) / det;
      }
  }
  void apply(double F[4][3]) const {
    if (!ok) return;
    double M[3] = {0, 0, 0};
    for (int a = 0; a < 4; ++a) {
      double m[3];
      cross(r[a], F[a], m);
      for (int i = 0; i < 3; ++i) M[i] += m[i];
    }
    double c[3];
    for (int i = 0; i < 3; ++i) c[i] = inv[i][0] * M[0] + inv[i][1] * M[1] + inv[i][2] * M[2];
    for (int a = 0; a < 4; ++a) {
      double d[3];
      cross(c, r[a], d);
      for (int i = 0; i < 3; ++i) F[a][i] -= d[i];
    }
  }
};

// One shell: forces into in.f / in.moment, stresses into in.stress_next / in.hg_next.
// Specialised on the membrane option and on plasticity (no per-element branches on them).
template <bool membrane, bool plastic>
void shell_element(const Model& m, const Part& p, const Material& mat, const double* zeta, const double* wt, int nip,
                   int32_t s, const PassInput& in, Acc& acc) {
  const int32_t* cn = &m.shell_conn[size_t(s) * 4];
  const int32_t* rc = &m.shell_rconn[size_t(s) * 4];
  double X[4][3];
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) X[a][i] = in.x[size_t(cn[a]) * 3 + size_t(i)];
  // Co-rotational frame.
  double d31[3], d42[3], e3[3], e1[3], e2[3];
  for (int i = 0; i < 3; ++i) { d31[i] = X[2][i] - X[0][i]; d42[i] = X[3][i] - X[1][i]; }
  cross(d31, d42, e3);
  const double n3 = std::sqrt(dot(e3, e3));
  for (double& c : e3) c /= n3;
  double r21[3];
  for (int i = 0; i < 3; ++i) r21[i] = X[1][i] - X[0][i];
  const double p21 = dot(r21, e3);
  for (int i = 0; i < 3; ++i) e1[i] = r21[i] - p21 * e3[i];
  const double n1 = std::sqrt(dot(e1, e1));
  for (double& c : e1) c /= n1;
  cross(e3, e1, e2);
  double xc[3] = {0, 0, 0};
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) xc[i] += 0.25 * X[a][i];
  double xh[4], yh[4];
  for (int a = 0; a < 4; ++a) {
    double r[3] = {X[a][0] - xc[0], X[a][1] - xc[1], X[a][2] - xc[2]};
    xh[a] = dot(r, e1);
    yh[a] = dot(r, e2);
  }
  const double A = 0.5 * ((xh[2] - xh[0]) * (yh[3] - yh[1]) - (xh[3] - xh[1]) * (yh[2] - yh[0]));
  if (!(A > 0) || !std::isfinite(A)) {
    if (acc.fail_shell < 0 || s < acc.fail_shell) { acc.fail_shell = s; acc.fail_kind = 1; }
    return;
  }
  const double i2A = 0.5 / A;
  const double B1[4] = {(yh[1] - yh[3]) * i2A, (yh[2] - yh[0]) * i2A, (yh[3] - yh[1]) * i2A, (yh[0] - yh[2]) * i2A};
  const double B2[4] = {(xh[3] - xh[1]) * i2A, (xh[0] - xh[2]) * i2A, (xh[1] - xh[3]) * i2A, (xh[2] - xh[0]) * i2A};
  // Local velocities and angular velocities.
  double vh[4][3], th[4][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  RigidRotationProjector projector;  // membrane shells only
  if (membrane) projector.build(X, xc);
  double V[4][3];
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) V[a][i] = in.v[size_t(cn[a]) * 3 + size_t(i)];
  if (membrane) projector.apply(V);  // the same projection as the forces (below)
  for (int a = 0; a < 4; ++a) {
    const double* va = V[a];
    vh[a][0] = dot(va, e1); vh[a][1] = dot(va, e2); vh[a][2] = dot(va, e3);
    if (!membrane) {
      const double* wa = in.w + size_t(rc[a]) * 3;
      th[a][0] = dot(wa, e1); th[a][1] = dot(wa, e2); th[a][2] = dot(wa, e3);
    }
  }
  double dxm = 0, dym = 0, gxym = 0, kx = 0, ky = 0, kxy = 0, gzx = 0, gyz = 0;
  for (int a = 0; a < 4; ++a) {
    dxm += B1[a] * vh[a][0];
    dym += B2[a] * vh[a][1];
    gxym += B2[a] * vh[a][0] + B1[a] * vh[a][1];
    kx += B1[a] * th[a][1];
    ky -= B2[a] * th[a][0];
    kxy += B2[a] * th[a][1] - B1[a] * th[a][0];
    gzx += B1[a] * vh[a][2] + 0.25 * th[a][1];
    gyz += B2[a] * vh[a][2] - 0.25 * th[a][0];
  }
  const double E = mat.youngs, nu = mat.poisson, G = mat.mu, ks = 5.0 / 6.0;
  const double Eb = E / (1.0 - nu * nu);
  const double t = p.shell_thickness_m, dt = in.dt;
  const int64_t ip0 = m.shell_ip_first[size_t(s)];
  const double* so = in.stress + ip0 * 5;
  double* sn = in.stress_next + ip0 * 5;
  double Nx = 0, Ny = 0, Nxy = 0, Mx = 0, My = 0, Mxy = 0, Qx = 0, Qy = 0, de = 0;
  for (int k = 0; k < nip; ++k) {
    const double z = membrane ? 0.0 : 0.5 * t * zeta[k];
    const double w = (membrane ? 1.0 : 0.5 * wt[k]) * t;  // thickness weight, m
    const double ex = (dxm + z * kx) * dt, ey = (dym + z * ky) * dt, gxy = (gxym + z * kxy) * dt;
    const double gz = membrane ? 0.0 : gzx * dt, gy = membrane ? 0.0 : gyz * dt;
    const double* o = so + 5 * k;
    double* q = sn + 5 * k;
    q[0] = o[0] + Eb * (ex + nu * ey);
    q[1] = o[1] + Eb * (ey + nu * ex);
    q[2] = o[2] + G * gxy;
    q[3] = o[3] + ks * G * gy;
    q[4] = o[4] + ks * G * gz;
    if (plastic) {
      const size_t ip = size_t(ip0 + k);
      double ep = in.eps_p[ip];
      plane_stress_return(mat, q, &ep);
      in.eps_p_next[ip] = ep;
    }
    de += w * 0.5 * ((o[0] + q[0]) * ex + (o[1] + q[1]) * ey + (o[2] + q[2]) * gxy + (o[3] + q[3]) * gy + (o[4] + q[4]) * gz);
    Nx += w * q[0]; Ny += w * q[1]; Nxy += w * q[2];
    Mx += w * z * q[0]; My += w * z * q[1]; Mxy += w * z * q[2];
    Qy += w * q[3]; Qx += w * q[4];
  }
  // Hourglass (stiffness form, local frame).
  const double hxs = xh[0] - xh[1] + xh[2] - xh[3], hys = yh[0] - yh[1] + yh[2] - yh[3];
  const double hsg[4] = {1, -1, 1, -1};
  double gam[4];
  double BB = 0;
  for (int a = 0; a < 4; ++a) { gam[a] = hsg[a] - hxs * B1[a] - hys * B2[a]; BB += B1[a] * B1[a] + B2[a] * B2[a]; }
  double qr[5] = {0, 0, 0, 0, 0};  // rates: M1, M2, w, B1, B2
  for (int a = 0; a < 4; ++a) {
    qr[0] += gam[a] * vh[a][0]; qr[1] += gam[a] * vh[a][1]; qr[2] += gam[a] * vh[a][2];
    qr[3] += gam[a] * th[a][0]; qr[4] += gam[a] * th[a][1];
  }
  const double c = p.hourglass_coef;
  const double rM = c * E * t * A * BB / 8.0;
  const double rW = membrane ? 0.0 : c * ks * G * t * t * t * BB / 12.0;
  const double rB = membrane ? 0.0 : c * E * t * t * t * A * BB / 192.0;
  const double rr[5] = {rM, rM, rW, rB, rB};
  const double* ho = in.hg + size_t(s) * 5;
  double* hn = in.hg_next + size_t(s) * 5;
  double dhg = 0;
  for (int k = 0; k < 5; ++k) {
    hn[k] = ho[k] + rr[k] * qr[k] * dt;
    dhg += 0.5 * (ho[k] + hn[k]) * qr[k] * dt;
  }
  if (!std::isfinite(Nx + Ny + Nxy + Mx + My + Mxy + Qx + Qy + hn[0] + hn[1] + hn[2] + hn[3] + hn[4])) {
    if (acc.fail_shell < 0 || s < acc.fail_shell) { acc.fail_shell = s; acc.fail_kind = 2; }
    return;
  }
  acc.e_int += A * de;
  acc.e_hg += dhg;
  // Nodal forces and moments (on the nodes: minus the resisting ones), back to world.
  double F[4][3];
  for (int a = 0; a < 4; ++a) {
    const double fx = A * (B1[a] * Nx + B2[a] * Nxy) + gam[a] * hn[0];
    const double fy = A * (B2[a] * Ny + B1[a] * Nxy) + gam[a] * hn[1];
    const double fz = A * (B1[a] * Qx + B2[a] * Qy) + gam[a] * hn[2];
    for (int i = 0; i < 3; ++i) F[a][i] = fx * e1[i] + fy * e2[i] + fz * e3[i];
  }
  if (membrane) projector.apply(F);
  for (int a = 0; a < 4; ++a) {
    double* f = in.f + size_t(cn[a]) * 3;
    for (int i = 0; i < 3; ++i) f[i] -= F[a][i];
    if (!membrane) {
      const double mx = -A * (B2[a] * My + B1[a] * Mxy + 0.25 * Qy) + gam[a] * hn[3];
      const double my = A * (B1[a] * Mx + B2[a] * Mxy + 0.25 * Qx) + gam[a] * hn[4];
      double* mm = in.moment + size_t(rc[a]) * 3;
      for (int i = 0; i < 3; ++i) mm[i] -= mx * e1[i] + my * e2[i];
    }
  }
  // Stable time step: L = A / longest side, c = sqrt(E / (rho (1 - nu^2))).
  double lmax2 = 0;
  for (int a = 0; a < 4; ++a) {
    const int b = (a + 1) % 4;
    double l2 = 0;
    for (int i = 0; i < 3; ++i) { const double d = X[b][i] - X[a][i]; l2 += d * d; }
    lmax2 = std::max(lmax2, l2);
  }
  double dte = A * std::sqrt(mat.density / (Eb * lmax2));
  if (in.added_mass) {  // mass scaling (shell.hpp): dt ~ sqrt(mass)
    const double me = mat.density * t * m.shell_area0[size_t(s)];
    const double mt = me + in.added_mass[s];
    dte *= std::sqrt(mt / me);
    if (in.ms_target_dt > 0 && dte < in.ms_target_dt) {
      const double r = in.ms_target_dt / dte;
      in.added_mass[s] += mt * (r * r - 1.0);
      acc.mass_changed = true;
      dte = in.ms_target_dt;
    }
  }
  if (dte < acc.dt_min || (dte == acc.dt_min && s < acc.dt_shell)) { acc.dt_min = dte; acc.dt_shell = s; }
}

}  // namespace

Acc pass(const Model& m, int threads, const PassInput& in, std::vector<Acc>& acc) {
  for (auto& a : acc) a = Acc();
  if (in.part_acc) std::fill(in.part_acc, in.part_acc + size_t(threads) * 2 * m.parts.size(), 0.0);
  const int32_t nr = m.num_rot();
#pragma omp parallel num_threads(threads)
  {
    Acc& my = acc[size_t(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (int32_t k = 0; k < 3 * nr; ++k) in.moment[k] = 0.0;
    double* pa = in.part_acc ? in.part_acc + size_t(omp_get_thread_num()) * 2 * m.parts.size() : nullptr;
    for (size_t p = 0; p < m.parts.size(); ++p) {
      const Part& part = m.parts[p];
      if (!part.is_shell() || part.rigid) continue;
      const double ei0 = my.e_int, eh0 = my.e_hg;
      const Material& mat = m.materials[size_t(part.material)];
      const int nip = part_ips(part);
      const double* zeta = part.shell_zeta.data();
      const double* wt = part.shell_weight.data();
      for (size_t c = 0; c + 1 < part.shell_colour_start.size(); ++c) {
        const int32_t s0 = part.shell_colour_start[c], s1 = part.shell_colour_start[c + 1];
        const bool plastic = mat.kind == MaterialKind::ElasticPlastic;
        if (part.shell_membrane) {
          if (plastic) {
#pragma omp for schedule(static)
            for (int32_t s = s0; s < s1; ++s) shell_element<true, true>(m, part, mat, zeta, wt, nip, s, in, my);
          } else {
#pragma omp for schedule(static)
            for (int32_t s = s0; s < s1; ++s) shell_element<true, false>(m, part, mat, zeta, wt, nip, s, in, my);
          }
        } else if (plastic) {
#pragma omp for schedule(static)
          for (int32_t s = s0; s < s1; ++s) shell_element<false, true>(m, part, mat, zeta, wt, nip, s, in, my);
        } else {
#pragma omp for schedule(static)
          for (int32_t s = s0; s < s1; ++s) shell_element<false, false>(m, part, mat, zeta, wt, nip, s, in, my);
        }
      }
      if (pa) { pa[2 * p] += my.e_int - ei0; pa[2 * p + 1] += my.e_hg - eh0; }
    }
  }
  Acc tot;
  for (const auto& a : acc) {
    tot.e_int += a.e_int; tot.e_hg += a.e_hg;
    tot.mass_changed |= a.mass_changed;
    if (a.dt_min < tot.dt_min || (a.dt_min == tot.dt_min && a.dt_shell < tot.dt_shell)) { tot.dt_min = a.dt_min; tot.dt_shell = a.dt_shell; }
    if (a.fail_shell >= 0 && (tot.fail_shell < 0 || a.fail_shell < tot.fail_shell)) { tot.fail_shell = a.fail_shell; tot.fail_kind = a.fail_kind; }
  }
  return tot;
}

void add_scaled_mass(const Model& m, const double* added_mass, double* node_mass, double* rot_inertia) {
  for (int32_t s = 0; s < m.num_shells(); ++s) {
    const double q = 0.25 * added_mass[s];
    if (q == 0) continue;
    const double t = m.parts[size_t(m.shell_part[size_t(s)])].shell_thickness_m;
    const double ri = q * (m.shell_area0[size_t(s)] + 0.25 * t * t);
    for (int a = 0; a < 4; ++a) {
      if (node_mass) node_mass[m.shell_conn[size_t(s) * 4 + size_t(a)]] += q;
      const int32_t r = m.shell_rconn[size_t(s) * 4 + size_t(a)];
      if (rot_inertia && r >= 0) rot_inertia[r] += ri;
    }
  }
}

namespace {
// Co-rotational frame (rows e1, e2, e3) and projected local coordinates of a quad's nodes.
void local_frame(const double X[4][3], double R[9], double xh[4], double yh[4]) {
  double d31[3], d42[3], r21[3];
  for (int i = 0; i < 3; ++i) { d31[i] = X[2][i] - X[0][i]; d42[i] = X[3][i] - X[1][i]; r21[i] = X[1][i] - X[0][i]; }
  double* e1 = R; double* e2 = R + 3; double* e3 = R + 6;
  cross(d31, d42, e3);
  const double n3 = std::sqrt(dot(e3, e3));
  for (int i = 0; i < 3; ++i) e3[i] /= n3;
  const double p = dot(r21, e3);
  for (int i = 0; i < 3; ++i) e1[i] = r21[i] - p * e3[i];
  const double n1 = std::sqrt(dot(e1, e1));
  for (int i = 0; i < 3; ++i) e1[i] /= n1;
  cross(e3, e1, e2);
  double xc[3] = {0, 0, 0};
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) xc[i] += 0.25 * X[a][i];
  for (int a = 0; a < 4; ++a) {
    const double r[3] = {X[a][0] - xc[0], X[a][1] - xc[1], X[a][2] - xc[2]};
    xh[a] = dot(r, e1);
    yh[a] = dot(r, e2);
  }
}
}  // namespace

void output_measures(const Model& m, const std::vector<double>& x, const std::vector<double>& shell_stress, int32_t s,
                     double* stress6_W, double* max_principal_strain) {
  const int32_t* cn = &m.shell_conn[size_t(s) * 4];
  double X0[4][3], X1[4][3];
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) {
      X0[a][i] = m.X[size_t(cn[a]) * 3 + size_t(i)];
      X1[a][i] = x.size() == m.X.size() ? x[size_t(cn[a]) * 3 + size_t(i)] : X0[a][i];
    }
  double R0[9], R1[9], x0[4], y0[4], x1[4], y1[4];
  local_frame(X0, R0, x0, y0);
  local_frame(X1, R1, x1, y1);
  // In-plane F = dx^/dX^ at the centroid from the reference gradients; C = F^T F.
  const double A0 = 0.5 * ((x0[2] - x0[0]) * (y0[3] - y0[1]) - (x0[3] - x0[1]) * (y0[2] - y0[0]));
  const double B1[4] = {(y0[1] - y0[3]) / (2 * A0), (y0[2] - y0[0]) / (2 * A0), (y0[3] - y0[1]) / (2 * A0), (y0[0] - y0[2]) / (2 * A0)};
  const double B2[4] = {(x0[3] - x0[1]) / (2 * A0), (x0[0] - x0[2]) / (2 * A0), (x0[1] - x0[3]) / (2 * A0), (x0[2] - x0[0]) / (2 * A0)};
  double F[2][2] = {{0, 0}, {0, 0}};
  for (int a = 0; a < 4; ++a) {
    F[0][0] += x1[a] * B1[a]; F[0][1] += x1[a] * B2[a];
    F[1][0] += y1[a] * B1[a]; F[1][1] += y1[a] * B2[a];
  }
  const double c11 = F[0][0] * F[0][0] + F[1][0] * F[1][0], c22 = F[0][1] * F[0][1] + F[1][1] * F[1][1];
  const double c12 = F[0][0] * F[0][1] + F[1][0] * F[1][1];
  const double lam2 = 0.5 * (c11 + c22) + std::sqrt(0.25 * (c11 - c22) * (c11 - c22) + c12 * c12);
  *max_principal_strain = std::sqrt(std::max(lam2, 0.0)) - 1.0;
  // Stress of the point with the largest von Mises stress, local -> world: sigma_W = R^T sigma R.
  for (int k = 0; k < 6; ++k) stress6_W[k] = 0;
  const int64_t i0 = m.shell_ip_first[size_t(s)], i1 = m.shell_ip_first[size_t(s) + 1];
  if (shell_stress.size() < size_t(i1) * 5) return;
  int64_t best = i0;
  for (int64_t i = i0; i < i1; ++i)
    if (von_mises(&shell_stress[size_t(i) * 5]) > von_mises(&shell_stress[size_t(best) * 5])) best = i;
  const double* q = &shell_stress[size_t(best) * 5];
  const double L[3][3] = {{q[0], q[2], q[4]}, {q[2], q[1], q[3]}, {q[4], q[3], 0.0}};
  double W[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double v = 0;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) v += R1[3 * a + i] * L[a][b] * R1[3 * b + j];
      W[i][j] = v;
    }
  stress6_W[0] = W[0][0]; stress6_W[1] = W[1][1]; stress6_W[2] = W[2][2];
  stress6_W[3] = W[0][1]; stress6_W[4] = W[1][2]; stress6_W[5] = W[2][0];
}

void pressure_forces(const Model& m, const double* x, double t, double* f) {
  for (const auto& sp : m.shell_pressures) {
    const double p = sp.scale * sp.history.eval(t);
    if (p == 0) continue;
    for (int32_t s : sp.shells) {
      const int32_t* cn = &m.shell_conn[size_t(s) * 4];
      double d31[3], d42[3], n[3];
      for (int i = 0; i < 3; ++i) {
        d31[i] = x[size_t(cn[2]) * 3 + size_t(i)] - x[size_t(cn[0]) * 3 + size_t(i)];
        d42[i] = x[size_t(cn[3]) * 3 + size_t(i)] - x[size_t(cn[1]) * 3 + size_t(i)];
      }
      cross(d31, d42, n);  // = 2 A n_hat (vector area x 2)
      for (int a = 0; a < 4; ++a)
        for (int i = 0; i < 3; ++i) f[size_t(cn[a]) * 3 + size_t(i)] += p * n[i] * 0.125;
    }
  }
}

}  // namespace shell
}  // namespace occusim::fe
