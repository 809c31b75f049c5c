#include "model/robot_model.h"

#include <cmath>
#include <deque>
#include <set>
#include <stdexcept>

#include "model/simbody_access.h"

namespace apverify::model {
namespace {

SimTK::Rotation ToSimTK(const Eigen::Matrix3d& R) {
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R(i, j);
  return SimTK::Rotation(m);  // re-orthonormalizes rounding errors
}

SimTK::Vec3 ToSimTK(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d ToEigen(const SimTK::Transform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const SimTK::Rotation& R = X.R();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = R.asMat33()(i, j);
    out.translation()[i] = X.p()[i];
  }
  return out;
}

}  // namespace

RobotModel::RobotModel(RobotDescription description)
    : description_(std::move(description)), impl_(std::make_unique<Impl>()) {
  const RobotDescription& d = description_;
  const int nb = static_cast<int>(d.bodies.size());
  if (nb == 0) throw std::invalid_argument("RobotModel: the description has no bodies");
  std::vector<int> parent_joint(nb, -1);
  for (size_t j = 0; j < d.joints.size(); ++j) parent_joint[d.FindBody(d.joints[j].child)] = static_cast<int>(j);
  int root = -1;
  for (int b = 0; b < nb; ++b)
    if (parent_joint[b] < 0) root = b;

  Impl& s = *impl_;
  s.mobod.assign(nb, SimTK::MobilizedBodyIndex());
  base_body_.assign(nb, false);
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

  // Breadth first from the root, so that every parent exists before its child.
  SimTK::MobilizedBody::Weld root_mobod(s.matter.Ground(), SimTK::Transform(), body_of(root),
                                        SimTK::Transform());
  s.mobod[root] = root_mobod.getMobilizedBodyIndex();
  base_body_[root] = true;
  std::deque<int> todo{root};
  while (!todo.empty()) {
    const int p = todo.front();
    todo.pop_front();
    for (size_t j = 0; j < d.joints.size(); ++j) {
      const JointDescription& jd = d.joints[j];
      if (jd.parent != d.bodies[p].name) continue;
      const int c = d.FindBody(jd.child);
      // A handle of our own: the subsystem's list of bodies grows (and moves)
      // while the child is added.
      SimTK::MobilizedBody parent = s.matter.updMobilizedBody(s.mobod[p]);
      const SimTK::Transform X_PJ(ToSimTK(RotationFromRpy(jd.rpy)), ToSimTK(jd.xyz));
      SimTK::MobilizedBodyIndex index;
      if (jd.type == JointType::kFixed) {
        index = SimTK::MobilizedBody::Weld(parent, X_PJ, body_of(c), SimTK::Transform())
                    .getMobilizedBodyIndex();
        base_body_[c] = base_body_[p];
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
        Dof dof;
        dof.name = jd.name;
        dof.type = jd.type;
        dof.joint = static_cast<int>(j);
        dof.body = c;
        dof.lower = jd.lower;
        dof.upper = jd.upper;
        dof.effort = jd.effort;
        dof.damping = jd.damping;
        dofs_.push_back(dof);
        if (jd.damping > 0)
          SimTK::Force::MobilityLinearDamper(s.forces, s.matter.getMobilizedBody(index),
                                             SimTK::MobilizerUIndex(0), jd.damping);
      }
      s.mobod[c] = index;
      todo.push_back(c);
    }
  }

  SimTK::Force::Gravity(s.forces, s.matter, ToSimTK(d.gravity));
  s.actuators = new SimTK::Force::DiscreteForces(s.forces, s.matter);
  s.system.realizeTopology();
  s.default_state = s.system.getDefaultState();
  s.system.realizeModel(s.default_state);
  for (const Dof& dof : dofs_) {
    const SimTK::MobilizedBody& mb = s.matter.getMobilizedBody(s.mobod[dof.body]);
    s.q_index.push_back(mb.getFirstQIndex(s.default_state));
  }
  // The dofs that move each body: those of its joint and its ancestors'.
  body_dofs_.assign(nb, {});
  for (int b = 0; b < nb; ++b)
    for (int at = b; parent_joint[at] >= 0; at = d.FindBody(d.joints[parent_joint[at]].parent))
      for (int k = 0; k < num_dofs(); ++k)
        if (dofs_[k].joint == parent_joint[at]) body_dofs_[b].push_back(k);

  // Collision pairs P_c.
  std::set<std::pair<int, int>> excluded;
  for (const auto& j : d.joints) {
    const int a = d.FindBody(j.parent), b = d.FindBody(j.child);
    excluded.insert({std::min(a, b), std::max(a, b)});
  }
  for (const auto& off : d.disabled_collisions) {
    const int a = d.FindBody(off.a), b = d.FindBody(off.b);
    excluded.insert({std::min(a, b), std::max(a, b)});
  }
  std::vector<geometry::CollisionBody> bodies;
  for (const auto& b : d.bodies) bodies.push_back({b.name, b.collision});
  for (int a = 0; a < nb; ++a)
    for (int b = a + 1; b < nb; ++b) {
      if (d.bodies[a].collision.empty() || d.bodies[b].collision.empty()) continue;
      if (base_body_[a] && base_body_[b]) continue;
      if (excluded.count({a, b})) continue;
      pairs_.push_back({a, b});
    }
  if (!pairs_.empty())
    world_ = std::make_unique<geometry::CollisionWorld>(std::move(bodies), pairs_);
}

RobotModel::~RobotModel() = default;

double RobotModel::total_mass() const { return description_.total_mass(); }

double RobotModel::moving_mass() const {
  double m = 0;
  for (int b = 0; b < num_bodies(); ++b)
    if (!base_body_[b]) m += description_.bodies[b].mass;
  return m;
}

Eigen::VectorXd RobotModel::lower_limits() const {
  Eigen::VectorXd v(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) v[i] = dofs_[i].lower;
  return v;
}
Eigen::VectorXd RobotModel::upper_limits() const {
  Eigen::VectorXd v(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) v[i] = dofs_[i].upper;
  return v;
}
Eigen::VectorXd RobotModel::effort_limits() const {
  Eigen::VectorXd v(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) v[i] = dofs_[i].effort;
  return v;
}

const std::vector<std::pair<int, int>>& RobotModel::collision_pairs() const { return pairs_; }

ModelData::ModelData() : impl_(std::make_unique<Impl>()) {}
ModelData::~ModelData() = default;

std::unique_ptr<ModelData> RobotModel::MakeData() const {
  std::unique_ptr<ModelData> data(new ModelData());
  const int n = num_dofs();
  ModelData::Impl& di = *data->impl_;
  di.state = impl_->default_state;
  di.M.resize(n, n);
  di.f.resize(n);
  di.body_forces.resize(impl_->matter.getNumBodies());
  di.zero_u.resize(0);
  di.zero_forces.resize(0);
  di.zero_body_forces.resize(0);
  data->X_WB_.assign(num_bodies(), Eigen::Isometry3d::Identity());
  data->axis_W_.assign(n, Eigen::Vector3d::Zero());
  data->origin_W_.assign(n, Eigen::Vector3d::Zero());
  data->q_ = Eigen::VectorXd::Zero(n);
  data->qdot_ = Eigen::VectorXd::Zero(n);
  SetState(data->q_, data->qdot_, data.get());
  return data;
}

void RobotModel::SetState(const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& qdot, ModelData* data) const {
  const int n = num_dofs();
  if (q.size() != n || qdot.size() != n)
    throw std::invalid_argument("RobotModel::SetState: q has " + std::to_string(q.size()) +
                                " and qdot " + std::to_string(qdot.size()) +
                                " entries; the model has " + std::to_string(n) + " dofs");
  SimTK::State& st = data->impl_->state;
  for (int i = 0; i < n; ++i) {
    st.updQ()[impl_->q_index[i]] = q[i];
    st.updU()[impl_->q_index[i]] = qdot[i];
  }
  data->q_ = q;
  data->qdot_ = qdot;
  impl_->system.realize(st, SimTK::Stage::Velocity);
  for (int b = 0; b < num_bodies(); ++b)
    data->X_WB_[b] = ToEigen(impl_->matter.getMobilizedBody(impl_->mobod[b]).getBodyTransform(st));
  for (int i = 0; i < n; ++i) {
    const Eigen::Isometry3d& X = data->X_WB_[dofs_[i].body];
    data->axis_W_[i] = X.linear() * description_.joints[dofs_[i].joint].axis;
    data->origin_W_[i] = X.translation();
  }
}

void RobotModel::CalcMassMatrix(const ModelData& data, Eigen::MatrixXd* M) const {
  const int n = num_dofs();
  SimTK::Matrix& Ms = data.impl_->M;
  impl_->matter.calcM(data.impl_->state, Ms);
  M->resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) (*M)(i, j) = Ms(impl_->q_index[i], impl_->q_index[j]);
}

void RobotModel::CalcMassMatrixInverse(const ModelData& data, Eigen::MatrixXd* M_inv) const {
  const int n = num_dofs();
  SimTK::Matrix& Ms = data.impl_->M;
  impl_->matter.calcMInv(data.impl_->state, Ms);
  M_inv->resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) (*M_inv)(i, j) = Ms(impl_->q_index[i], impl_->q_index[j]);
}

void RobotModel::CalcGravityCompensation(const ModelData& data, Eigen::VectorXd* g) const {
  // The generalized force of gravity is J^T F over the bodies' weights; the
  // compensation is its negative.
  const SimTK::State& st = data.impl_->state;
  auto& F = data.impl_->body_forces;
  F.setToZero();
  const SimTK::Vec3 gW = ToSimTK(description_.gravity);
  for (int b = 0; b < num_bodies(); ++b) {
    if (base_body_[b]) continue;
    const auto& mb = impl_->matter.getMobilizedBody(impl_->mobod[b]);
    const SimTK::Vec3 weight = description_.bodies[b].mass * gW;
    const SimTK::Vec3 r = mb.getBodyRotation(st) * ToSimTK(description_.bodies[b].com);
    F[impl_->mobod[b]] = SimTK::SpatialVec(r % weight, weight);
  }
  impl_->matter.multiplyBySystemJacobianTranspose(st, F, data.impl_->f);
  g->resize(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) (*g)[i] = -data.impl_->f[impl_->q_index[i]];
}

void RobotModel::CalcBiasForces(const ModelData& data, Eigen::VectorXd* c) const {
  impl_->matter.calcResidualForceIgnoringConstraints(
      data.impl_->state, data.impl_->zero_forces, data.impl_->zero_body_forces,
      data.impl_->zero_u, data.impl_->f);
  c->resize(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) (*c)[i] = data.impl_->f[impl_->q_index[i]];
}

double RobotModel::CalcKineticEnergy(const ModelData& data) const {
  return impl_->matter.calcKineticEnergy(data.impl_->state);
}

double RobotModel::CalcGravityPotential(const ModelData& data) const {
  double v = 0;
  for (int b = 0; b < num_bodies(); ++b) {
    if (base_body_[b]) continue;
    const Eigen::Vector3d p = data.X_WB_[b] * description_.bodies[b].com;
    v -= description_.bodies[b].mass * description_.gravity.dot(p);
  }
  return v;
}

const Eigen::Isometry3d& RobotModel::body_pose(const ModelData& data, int body) const {
  return data.X_WB_.at(body);
}

Eigen::Vector3d RobotModel::CalcPointPosition(const ModelData& data, int body,
                                              const Eigen::Vector3d& p_BQ) const {
  return data.X_WB_.at(body) * p_BQ;
}

void RobotModel::CalcPointJacobian(const ModelData& data, int body, const Eigen::Vector3d& p_WQ,
                                   Eigen::Matrix3Xd* J) const {
  // Column k is the velocity of the point per unit rate of dof k, for the
  // dofs that move the body: a_k x (p - o_k) for a revolute joint, a_k for a
  // prismatic one (a_k the world axis, o_k a point on it).
  J->resize(3, num_dofs());
  J->setZero();
  for (int k : body_dofs_[body]) {
    if (dofs_[k].type == JointType::kRevolute)
      J->col(k) = data.axis_W_[k].cross(p_WQ - data.origin_W_[k]);
    else
      J->col(k) = data.axis_W_[k];
  }
}

Proximity RobotModel::MakeProximity() const {
  Proximity p;
  const int n = num_dofs();
  p.closest.J_i = Eigen::Matrix3Xd::Zero(3, n);
  p.closest.J_j = Eigen::Matrix3Xd::Zero(3, n);
  p.within.assign(pairs_.size(), p.closest);
  return p;
}

void RobotModel::CalcProximity(ModelData* data, double cutoff, geometry::Backend backend,
                               Proximity* out) const {
  if (!world_) throw std::logic_error("RobotModel::CalcProximity: the robot has no collision pairs");
  world_->Query(data->X_WB_, cutoff, backend, &data->query_);
  auto fill = [&](const geometry::PairResult& r, PairProximity* p) {
    p->body_i = r.body_a;
    p->body_j = r.body_b;
    p->distance = r.distance;
    p->p_Wi = r.p_WA;
    p->p_Wj = r.p_WB;
    p->e_ij = r.e_BA_W;
    CalcPointJacobian(*data, r.body_a, r.p_WA, &p->J_i);
    CalcPointJacobian(*data, r.body_b, r.p_WB, &p->J_j);
  };
  fill(data->query_.closest, &out->closest);
  const auto& within = data->query_.within;
  if (out->within.size() < within.size()) out->within.resize(within.size(), out->closest);
  out->num_within = static_cast<int>(within.size());
  for (size_t k = 0; k < within.size(); ++k) fill(within[k], &out->within[k]);
}

}  // namespace apverify::model
