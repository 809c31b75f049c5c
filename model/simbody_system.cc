// The Simbody side of a RobotModel: its systems (built alike, one per
// concurrent plant) and the operators only Simbody has.
#include <Eigen/Geometry>

#include "model/robot_model.h"
#include "model/simbody_access.h"
#include "model/simbody_plant.h"

namespace apverify::model {
namespace {

SimTK::Rotation ToSimTK(const Eigen::Matrix3d& R) {
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R(i, j);
  return SimTK::Rotation(m);  // re-orthonormalizes rounding errors
}

SimTK::Vec3 ToSimTK(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

// The continuous controller's forces inside the dynamics: the run's
// ContinuousSlot is found through a discrete variable of the State, so that
// one system serves every run (and thread); sampled runs hold a null slot.
class ContinuousForce : public SimTK::Force::Custom::Implementation {
 public:
  ContinuousForce(const SimTK::GeneralForceSubsystem& forces, SimTK::DiscreteVariableIndex* slot,
                  const std::vector<int>* q_index)
      : forces_(forces), slot_(slot), q_index_(q_index) {}
  void realizeTopology(SimTK::State& state) const override {
    *slot_ = forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics,
                                              new SimTK::Value<ContinuousSlot*>(nullptr));
  }
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const override {
    ContinuousSlot* slot =
        SimTK::Value<ContinuousSlot*>::downcast(forces_.getDiscreteVariable(state, *slot_));
    if (slot == nullptr || slot->callback == nullptr) return;
    const std::vector<int>& qi = *q_index_;
    for (size_t i = 0; i < qi.size(); ++i) {
      slot->q[i] = state.getQ()[qi[i]];
      slot->qdot[i] = state.getU()[qi[i]];
    }
    slot->callback->CalcForce(state.getTime(), slot->q, slot->qdot, &slot->tau);
    for (size_t i = 0; i < qi.size(); ++i) mobility_forces[qi[i]] += slot->tau[i];
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::GeneralForceSubsystem& forces_;
  SimTK::DiscreteVariableIndex* slot_;
  const std::vector<int>* q_index_;
};

}  // namespace

std::unique_ptr<SimbodySystem> RobotModel::BuildSimbody() const {
  const RobotDescription& d = description_;
  const int nb = num_bodies();
  auto sys = std::make_unique<SimbodySystem>();
  SimbodySystem& s = *sys;
  s.mobod.assign(nb, SimTK::MobilizedBodyIndex());
  auto body_of = [&](int b) {
    const BodyDescription& bd = d.bodies[b];
    const SimTK::Inertia I_com(SimTK::Mat33(bd.inertia_com(0, 0), bd.inertia_com(0, 1),
                                            bd.inertia_com(0, 2), bd.inertia_com(1, 0),
                                            bd.inertia_com(1, 1), bd.inertia_com(1, 2),
                                            bd.inertia_com(2, 0), bd.inertia_com(2, 1),
                                            bd.inertia_com(2, 2)));
    const SimTK::Vec3 com = ToSimTK(bd.com);
    return SimTK::Body::Rigid(
        SimTK::MassProperties(bd.mass, com, I_com.shiftFromMassCenter(com, bd.mass)));
  };
  // The fixed base is Simbody's Ground: its bodies cannot move, and leaving
  // them out makes every realize cheaper. X_G holds their poses in the world.
  std::vector<SimTK::Transform> X_G(nb);
  for (const Link& l : links_) {
    if (l.parent < 0) {
      s.mobod[l.body] = SimTK::GroundIndex;
      continue;
    }
    const JointDescription& jd = d.joints[l.joint];
    const int p = l.parent, c = l.body;
    // A handle of our own: the subsystem's list of bodies grows (and moves)
    // while the child is added.
    SimTK::MobilizedBody parent = s.matter.updMobilizedBody(s.mobod[p]);
    // A joint on the fixed base is a joint on Ground, at the base body's pose.
    const SimTK::Transform X_PJ =
        (base_body_[p] ? X_G[p] : SimTK::Transform()) *
        SimTK::Transform(ToSimTK(Eigen::Matrix3d(l.X_PJ.linear())),
                         ToSimTK(Eigen::Vector3d(l.X_PJ.translation())));
    SimTK::MobilizedBodyIndex index;
    if (jd.type == JointType::kFixed && base_body_[p]) {
      index = SimTK::GroundIndex;
      X_G[c] = X_PJ;
    } else if (jd.type == JointType::kFixed) {
      index = SimTK::MobilizedBody::Weld(parent, X_PJ, body_of(c), SimTK::Transform())
                  .getMobilizedBodyIndex();
    } else {
      // Simbody's pin turns about its frame's z axis and its slider moves
      // along x: align that axis with the joint's, on both sides, so that
      // the child frame is the joint frame moved along or about `axis`.
      const bool pin = jd.type == JointType::kRevolute;
      const SimTK::Rotation R_JF =
          pin ? SimTK::Rotation(SimTK::UnitVec3(ToSimTK(jd.axis)), SimTK::ZAxis)
              : SimTK::Rotation(SimTK::UnitVec3(ToSimTK(jd.axis)), SimTK::XAxis);
      const SimTK::Transform X_PF = X_PJ * SimTK::Transform(R_JF);
      const SimTK::Transform X_BM(R_JF);
      if (pin)
        index = SimTK::MobilizedBody::Pin(parent, X_PF, body_of(c), X_BM).getMobilizedBodyIndex();
      else
        index = SimTK::MobilizedBody::Slider(parent, X_PF, body_of(c), X_BM)
                    .getMobilizedBodyIndex();
      if (jd.damping > 0)
        SimTK::Force::MobilityLinearDamper(s.forces, s.matter.getMobilizedBody(index),
                                           SimTK::MobilizerUIndex(0), jd.damping);
      // The joint's end stops (the fast plant applies the same law, CalcStopForce).
      const Dof& dof = dofs_[l.dof];
      SimTK::Force::MobilityLinearStop(s.forces, s.matter.getMobilizedBody(index),
                                       SimTK::MobilizerQIndex(0), dof.stop_stiffness,
                                       dof.stop_dissipation, dof.lower, dof.upper);
    }
    s.mobod[c] = index;
  }
  // One thread: the forces are cheap, a thread pool per realization is not,
  // and a falsifier runs simulations on its own threads.
  s.forces.setNumberOfThreads(1);
  SimTK::Force::Gravity(s.forces, s.matter, ToSimTK(d.gravity));
  s.actuators = std::make_unique<SimTK::Force::DiscreteForces>(s.forces, s.matter);
  // The coordinate indices are filled in once the model is realized (below);
  // the force reads them only during a run.
  SimTK::Force::Custom(s.forces, new ContinuousForce(s.forces, &s.continuous_slot, &s.q_index));
  s.system.realizeTopology();
  s.default_state = s.system.getDefaultState();
  s.system.realizeModel(s.default_state);
  for (const Dof& dof : dofs_) {
    const SimTK::MobilizedBody& mb = s.matter.getMobilizedBody(s.mobod[dof.body]);
    s.q_index.push_back(mb.getFirstQIndex(s.default_state));
  }
  return sys;
}

SimbodyLease::SimbodyLease(const RobotModel& model) : model_(model) {
  auto& pool = SimbodyAccess::Pool(model);
  {
    std::lock_guard<std::mutex> lock(pool.mutex);
    if (!pool.free.empty()) {
      system_ = std::move(pool.free.back());
      pool.free.pop_back();
      return;
    }
    ++pool.built;
  }
  system_ = SimbodyAccess::Build(model);
}

SimbodyLease::~SimbodyLease() {
  auto& pool = SimbodyAccess::Pool(model_);
  std::lock_guard<std::mutex> lock(pool.mutex);
  pool.free.push_back(std::move(system_));
}

void RobotModel::CalcMassMatrixInverse(const ModelData& data, Eigen::MatrixXd* M_inv) const {
  const SimbodyLease lease(*this);
  const SimbodySystem& s = lease.get();
  SimTK::State st = s.default_state;
  const int n = num_dofs();
  for (int i = 0; i < n; ++i) {
    st.updQ()[s.q_index[i]] = data.q_[i];
    st.updU()[s.q_index[i]] = data.qdot_[i];
  }
  s.system.realize(st, SimTK::Stage::Velocity);
  SimTK::Matrix Ms;
  s.matter.calcMInv(st, Ms);
  M_inv->resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) (*M_inv)(i, j) = Ms(s.q_index[i], s.q_index[j]);
}

}  // namespace apverify::model
