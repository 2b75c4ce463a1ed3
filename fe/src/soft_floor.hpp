// Stability margin of a contact spring on a node (the soft-material floor of contact.hpp; the
// analytic bodies' floor is the same margin written with the slave's dt, analytic_rigid.cpp; the idea of LS-DYNA's SOFT=1): a node of mass m whose own elements are
// stable up to dt_e (their stiffness on it k_e = 4 m / dt_e^2 at the central-difference limit
// omega dt = 2, i.e. the contact's node cap k_cap = m / (8 dt_e^2)) can take an added spring of up to
//   k_margin = m / dt^2 - 8 k_cap = m (1 - (dt / dt_e)^2) / dt^2   (N/m)
// at the current step dt <= dt_e; the floor is soft_scale times it (each caller documents its range).
#pragma once

namespace occusim::fe::detail {

inline double soft_floor_margin(double mass_kg, double inv_dt2, double node_cap_N_per_m) {
  return mass_kg * inv_dt2 - 8 * node_cap_N_per_m;
}

}  // namespace occusim::fe::detail
