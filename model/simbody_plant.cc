#include "model/simbody_plant.h"

#include <cmath>
#include <stdexcept>

#include "model/simbody_access.h"

namespace apverify::model {
namespace {

std::unique_ptr<SimTK::Integrator> MakeIntegrator(SimbodyIntegrator type,
                                                  const SimTK::MultibodySystem& system) {
  switch (type) {
    case SimbodyIntegrator::kRkMerson:
      return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
    case SimbodyIntegrator::kRk3: return std::make_unique<SimTK::RungeKutta3Integrator>(system);
    case SimbodyIntegrator::kRk2: return std::make_unique<SimTK::RungeKutta2Integrator>(system);
    case SimbodyIntegrator::kVerlet: return std::make_unique<SimTK::VerletIntegrator>(system);
    case SimbodyIntegrator::kExplicitEuler:
      return std::make_unique<SimTK::ExplicitEulerIntegrator>(system);
    case SimbodyIntegrator::kCpodes: return std::make_unique<SimTK::CPodesIntegrator>(system);
  }
  throw std::invalid_argument("SimbodyPlant: unknown integrator");
}

}  // namespace

struct SimbodyPlant::Impl {
  SimbodyLease lease;  // a system of the model's, this run's alone
  const SimbodySystem& s;
  SimbodyIntegrator type;
  double accuracy, max_step;
  ContinuousSlot slot;
  bool continuous{false};
  std::unique_ptr<SimTK::Integrator> integ;
  SimTK::Vector f;        // actuator forces in Simbody's coordinate order
  SimTK::State scratch;   // for CalcAcceleration
  bool scratch_ready{false};

  Impl(const RobotModel& model, SimbodyIntegrator type, double accuracy, double max_step)
      : lease(model), s(lease.get()), type(type), accuracy(accuracy), max_step(max_step),
        f(lease->matter.getNumMobilities(), 0.0) {}
};

SimbodyPlant::SimbodyPlant(const RobotModel& model, SimbodyIntegrator type, double accuracy,
                           double max_step, ForceCallback* continuous)
    : model_(model) {
  if (!(accuracy > 0 && accuracy < 1))
    throw std::invalid_argument("SimbodyPlant: accuracy = " + std::to_string(accuracy) +
                                "; must be > 0 and < 1");
  if (!(max_step >= 0) || !std::isfinite(max_step))
    throw std::invalid_argument("SimbodyPlant: max_step = " + std::to_string(max_step) +
                                "; must be >= 0");
  impl_ = std::make_unique<Impl>(model, type, accuracy, max_step);
  const int n = model.num_dofs();
  impl_->continuous = continuous != nullptr;
  impl_->slot.callback = continuous;
  impl_->slot.q.setZero(n);
  impl_->slot.qdot.setZero(n);
  impl_->slot.tau.setZero(n);
}

SimbodyPlant::~SimbodyPlant() = default;

void SimbodyPlant::Reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                         double final_time, bool return_every_step) {
  const int n = model_.num_dofs();
  if (q.size() != n || qdot.size() != n)
    throw std::invalid_argument("SimbodyPlant::Reset: q has " + std::to_string(q.size()) +
                                " and qdot " + std::to_string(qdot.size()) +
                                " entries; the model has " + std::to_string(n) + " dofs");
  const SimbodySystem& s = impl_->s;
  SimTK::State state = s.default_state;
  for (int i = 0; i < n; ++i) {
    state.updQ()[s.q_index[i]] = q[i];
    state.updU()[s.q_index[i]] = qdot[i];
  }
  SimTK::Value<ContinuousSlot*>::updDowncast(
      s.forces.updDiscreteVariable(state, s.continuous_slot)) =
      impl_->continuous ? &impl_->slot : nullptr;
  impl_->integ = MakeIntegrator(impl_->type, s.system);
  impl_->integ->setAccuracy(impl_->accuracy);
  if (impl_->max_step > 0) impl_->integ->setMaximumStepSize(impl_->max_step);
  if (return_every_step) impl_->integ->setReturnEveryInternalStep(true);
  impl_->integ->setFinalTime(final_time);
  impl_->integ->initialize(state);
  failure_.clear();
}

SimbodyPlant::Status SimbodyPlant::AdvanceTo(double t_end, const Eigen::VectorXd& f,
                                             const std::function<bool()>& timed_out) {
  SimTK::Integrator& integ = *impl_->integ;
  const SimbodySystem& s = impl_->s;
  if (!impl_->continuous) {
    for (int i = 0; i < model_.num_dofs(); ++i) impl_->f[s.q_index[i]] = f[i];
    s.actuators->setAllMobilityForces(integ.updAdvancedState(), impl_->f);
    integ.reinitialize(SimTK::Stage::Dynamics, false);
  }
  long steps = 0;
  while (integ.getTime() < t_end - 1e-12) {
    integ.stepTo(t_end, impl_->continuous ? SimTK::Infinity : t_end);
    if (timed_out && ++steps % 256 == 0 && timed_out()) return Status::kTimedOut;
    if (integ.isSimulationOver() &&
        integ.getTerminationReason() != SimTK::Integrator::ReachedFinalTime) {
      failure_ = "integrator stopped: " +
                 SimTK::Integrator::getTerminationReasonString(integ.getTerminationReason());
      return Status::kFailed;
    }
    if (integ.isSimulationOver()) break;
  }
  return Status::kOk;
}

double SimbodyPlant::time() const { return impl_->integ ? impl_->integ->getTime() : 0.0; }

void SimbodyPlant::GetState(Eigen::VectorXd* q, Eigen::VectorXd* qdot) const {
  const SimTK::State& cur = impl_->integ->getState();
  const SimbodySystem& s = impl_->s;
  for (int i = 0; i < model_.num_dofs(); ++i) {
    (*q)[i] = cur.getQ()[s.q_index[i]];
    (*qdot)[i] = cur.getU()[s.q_index[i]];
  }
}

void SimbodyPlant::CalcAcceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                    const Eigen::VectorXd& f, Eigen::VectorXd* qddot) {
  const SimbodySystem& s = impl_->s;
  const int n = model_.num_dofs();
  if (!impl_->scratch_ready) impl_->scratch = s.default_state, impl_->scratch_ready = true;
  SimTK::State& st = impl_->scratch;
  for (int i = 0; i < n; ++i) {
    st.updQ()[s.q_index[i]] = q[i];
    st.updU()[s.q_index[i]] = qdot[i];
    impl_->f[s.q_index[i]] = f[i];
  }
  s.actuators->setAllMobilityForces(st, impl_->f);
  s.system.realize(st, SimTK::Stage::Acceleration);
  qddot->resize(n);
  for (int i = 0; i < n; ++i) (*qddot)[i] = st.getUDot()[s.q_index[i]];
}

double SimbodyPlant::CalcMechanicalEnergy() const {
  const SimTK::State& st = impl_->integ->getState();
  impl_->s.system.realize(st, SimTK::Stage::Dynamics);
  return impl_->s.matter.calcKineticEnergy(st) + impl_->s.system.calcPotentialEnergy(st);
}

long SimbodyPlant::num_steps_taken() const {
  return impl_->integ ? impl_->integ->getNumStepsTaken() : 0;
}
long SimbodyPlant::num_steps_attempted() const {
  return impl_->integ ? impl_->integ->getNumStepsAttempted() : 0;
}
long SimbodyPlant::num_realizations() const {
  return impl_->integ ? impl_->integ->getNumRealizations() : 0;
}

}  // namespace apverify::model
