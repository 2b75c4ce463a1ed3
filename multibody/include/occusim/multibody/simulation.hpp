// occusim::multibody — time integration of an OccupantModel (the mutable side).
// Models: integrates Simbody's equations of motion of the model from a State. Pipeline of one
// step: realize Velocity -> forces (gravity, pulse, joint resistance, FCL contact) at Dynamics ->
// articulated-body solve for du/dt at Acceleration -> integrator update of q, u (quaternion of a free
// root normalized by Simbody's projection).
// Methods: semi_explicit_euler (fixed step_s, one force evaluation per step: the method the FE
// coupling uses at the FE time step), rk_merson (error-controlled, accuracy = relative tolerance,
// step_s = maximum step: for validations), verlet (error-controlled, 2nd order).
// semi_explicit_euler is our own loop (Simbody's SemiExplicitEulerIntegrator's update without its
// per-step overhead: no second Position realization, no event machinery, no allocation):
//   u1 = u0 + h udot(t0, q0, u0);  q1 = q0 + h N(q0) u1;  normalize the root quaternion;
//   t1 = t0 + h;  realize(Dynamics) once (kinematics, forces) -> udot(t1, q1, u1) for the next step
// from our own articulated-body solve of the tree (simulation.cpp: Simbody's recursion in plain
// doubles, from Simbody's hinge matrices and Coriolis terms; equal to realize(Acceleration) to
// round-off, tests/multibody/test_forward_dynamics.cpp). Where the matter has constraints,
// prescribed motion or locked mobilizers, realize(Acceleration) instead.
// A step towards a target time that is shorter than step_s lands on it exactly.
// Units: s. Checkpoints: state() returns the whole mutable state; restore() restarts from one.
#pragma once
#include "occusim/multibody/occupant.hpp"

#include <memory>

namespace occusim::multibody {

struct IntegratorSettings {
  enum class Method { semi_explicit_euler, rk_merson, verlet } method = Method::rk_merson;
  double step_s = 1e-4;    // fixed step (semi_explicit_euler) or maximum step
  double accuracy = 1e-5;  // error-controlled methods
};

class Simulation {
public:
  Simulation(const OccupantModel& model, const SimTK::State& initial, const IntegratorSettings& settings);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void advance_to(double t_s);        // integrates until time t_s exactly
  void step();                        // one internal step (fixed-step methods: exactly step_s)
  // Realized to Acceleration (semi_explicit_euler: on demand; its udot is Simbody's, equal to the
  // one the loop integrates to round-off).
  const SimTK::State& state() const;
  double time_s() const;
  void restore(const SimTK::State& checkpoint);
  long steps_taken() const;
  const OccupantModel& model() const { return model_; }

private:
  void euler_step(double h_s);
  void realize_udot();  // state_ (any stage) -> realized to Dynamics, udot_ = its accelerations

  struct Aba;  // our articulated-body forward dynamics (simulation.cpp)

  const OccupantModel& model_;
  IntegratorSettings settings_;
  std::unique_ptr<SimTK::Integrator> integ_;  // error-controlled methods
  SimTK::State state_;                        // semi_explicit_euler: the state, realized to Dynamics
  SimTK::Vector udot_, qdot_, u1_;            // its accelerations and scratch (no allocation per step)
  std::unique_ptr<Aba> aba_;                  // null: Simbody's realize(Acceleration) instead
  bool has_quaternions_ = false;
  bool y_contiguous_ = false;                 // q and u are the first parts of one array y
  long steps_ = 0;
};

}  // namespace occusim::multibody
