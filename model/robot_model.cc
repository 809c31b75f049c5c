#include "model/robot_model.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <set>
#include <stdexcept>

#include "model/pose_util.h"
#include "model/simbody_access.h"

namespace apverify::model {
namespace {

using internal::RotationFromRpy;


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

  // Breadth first from the root, so that every parent comes before its
  // child. The fixed base is the root and what is welded to it.
  base_body_.assign(nb, false);
  base_body_[root] = true;
  links_.push_back(Link{root, -1, -1, -1, JointType::kFixed, Eigen::Isometry3d::Identity(),
                        Eigen::Vector3d::UnitZ()});
  std::deque<int> todo{root};
  while (!todo.empty()) {
    const int p = todo.front();
    todo.pop_front();
    for (size_t j = 0; j < d.joints.size(); ++j) {
      const JointDescription& jd = d.joints[j];
      if (jd.parent != d.bodies[p].name) continue;
      const int c = d.FindBody(jd.child);
      Link link;
      link.body = c;
      link.parent = p;
      link.joint = static_cast<int>(j);
      link.type = jd.type;
      link.X_PJ.linear() = RotationFromRpy(jd.rpy);
      link.X_PJ.translation() = jd.xyz;
      link.axis = jd.axis;
      if (jd.type == JointType::kFixed && base_body_[p]) base_body_[c] = true;
      if (jd.type != JointType::kFixed) {
        link.dof = static_cast<int>(dofs_.size());
        Dof dof;
        dof.name = jd.name;
        dof.type = jd.type;
        dof.joint = static_cast<int>(j);
        dof.body = c;
        dof.lower = jd.lower;
        dof.upper = jd.upper;
        dof.effort = jd.effort;
        dof.damping = jd.damping;
        dof.stop_stiffness = jd.stop_stiffness.value_or(jd.effort / kDefaultStopDeflection);
        dof.stop_dissipation = jd.stop_dissipation.value_or(kDefaultStopDissipation);
        dofs_.push_back(dof);
      }
      links_.push_back(link);
      todo.push_back(c);
    }
  }
  for (size_t i = 0; i < links_.size(); ++i)
    if (!base_body_[links_[i].body]) moving_links_.push_back(static_cast<int>(i));
  for (int b = 0; b < nb; ++b)
    if (!base_body_[b]) moving_bodies_.push_back(b);
  for (const Link& l : links_) tree_.push_back({l.body, l.parent, l.dof, l.type, l.X_PJ, l.axis});
  chain_ = ChainDynamics(tree_, d.bodies, base_body_, d.gravity, num_dofs());
  // The first Simbody system: it checks that Simbody accepts the model.
  std::unique_ptr<SimbodySystem> first = BuildSimbody();
  impl_->free.push_back(std::move(first));
  impl_->built = 1;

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

double RobotModel::CalcRangeExcursion(const Eigen::Ref<const Eigen::VectorXd>& q, int* dof) const {
  double worst = 0;
  int at = -1;
  for (int k = 0; k < num_dofs() && k < q.size(); ++k) {
    const double x = std::max(q[k] - dofs_[k].upper, dofs_[k].lower - q[k]);
    if (x > worst || std::isnan(x)) worst = x, at = k;
  }
  if (dof) *dof = at;
  return worst;
}


std::unique_ptr<ModelData> RobotModel::MakeData() const {
  std::unique_ptr<ModelData> data(new ModelData());
  const int n = num_dofs();
  data->X_WB_.assign(num_bodies(), Eigen::Isometry3d::Identity());
  data->w_WB_.assign(num_bodies(), Eigen::Vector3d::Zero());
  data->v_WBo_.assign(num_bodies(), Eigen::Vector3d::Zero());
  data->axis_W_.assign(n, Eigen::Vector3d::Zero());
  data->origin_W_.assign(n, Eigen::Vector3d::Zero());
  data->sin_q_.assign(n, 0.0);
  data->cos_q_.assign(n, 1.0);
  data->jv_.assign(n, Eigen::Vector3d::Zero());
  data->ijw_.assign(n, Eigen::Vector3d::Zero());
  data->acc_.setZero(3, num_bodies());
  data->alpha_.setZero(3, num_bodies());
  data->q_ = Eigen::VectorXd::Zero(n);
  data->qdot_ = Eigen::VectorXd::Zero(n);
  data->chain_ = chain_.MakeWorkspace();
  // Every link once, the fixed base's included: SetState and the dynamics
  // leave those (constant) entries as they are from here on.
  for (const Link& l : links_) LinkKinematics(l, data->q_, data->qdot_, data.get());
  for (const Link& l : links_) LinkBiasAcceleration(l, *data);
  return data;
}

void RobotModel::SetState(const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& qdot, ModelData* data) const {
  const int n = num_dofs();
  if (q.size() != n || qdot.size() != n)
    throw std::invalid_argument("RobotModel::SetState: q has " + std::to_string(q.size()) +
                                " and qdot " + std::to_string(qdot.size()) +
                                " entries; the model has " + std::to_string(n) + " dofs");
  data->q_ = q;
  data->qdot_ = qdot;
  for (int i : moving_links_) LinkKinematics(links_[i], q, qdot, data);
}

namespace {

// The rotation by the angle q about the unit axis a from s = sin q and
// c = cos q: Eigen::AngleAxisd(q, a).toRotationMatrix()'s operations, in its
// order (the same bits, given the same sine and cosine).
Eigen::Matrix3d RotationAbout(const Eigen::Vector3d& a, double s, double c) {
  const Eigen::Vector3d sin_a = s * a;
  const Eigen::Vector3d cos1_a = (1 - c) * a;
  Eigen::Matrix3d R;
  double t = cos1_a.x() * a.y();
  R(0, 1) = t - sin_a.z();
  R(1, 0) = t + sin_a.z();
  t = cos1_a.x() * a.z();
  R(0, 2) = t + sin_a.y();
  R(2, 0) = t - sin_a.y();
  t = cos1_a.y() * a.z();
  R(1, 2) = t - sin_a.x();
  R(2, 1) = t + sin_a.x();
  R.diagonal() = cos1_a.cwiseProduct(a).array() + c;
  return R;
}

}  // namespace

void RobotModel::LinkKinematics(const Link& l, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                ModelData* data) const {
  // Forward kinematics, parents first: X_WB = X_WP X_PJ X_JB(q), where the
  // joint moves the child about or along its axis.
  Eigen::Isometry3d& X = data->X_WB_[l.body];
  if (l.parent < 0) {
    X.setIdentity();
    data->w_WB_[l.body].setZero();
    data->v_WBo_[l.body].setZero();
    return;
  }
  const Eigen::Isometry3d& X_WP = data->X_WB_[l.parent];
  X = X_WP * l.X_PJ;
  const Eigen::Vector3d& w_P = data->w_WB_[l.parent];
  const Eigen::Vector3d r = X.translation() - X_WP.translation();
  Eigen::Vector3d w = w_P;
  Eigen::Vector3d v = data->v_WBo_[l.parent] + w_P.cross(r);
  if (l.dof >= 0) {
    const double qk = q[l.dof], qdk = qdot[l.dof];
    const Eigen::Vector3d a_W = X.linear() * l.axis;
    if (l.type == JointType::kRevolute) {
      double sq, cq;
      ::sincos(qk, &sq, &cq);  // what std::sin and std::cos give (glibc)
      data->sin_q_[l.dof] = sq;
      data->cos_q_[l.dof] = cq;
      X.linear() = X.linear() * RotationAbout(l.axis, sq, cq);
      w += qdk * a_W;
    } else {
      X.translation() += qk * a_W;
      v += w_P.cross(qk * a_W) + qdk * a_W;
    }
    data->axis_W_[l.dof] = a_W;
    data->origin_W_[l.dof] = X.translation();
  }
  data->w_WB_[l.body] = w;
  data->v_WBo_[l.body] = v;
}

double RobotModel::CalcKineticEnergy(const ModelData& data) const {
  double T = 0;
  for (int b = 0; b < num_bodies(); ++b) {
    if (base_body_[b]) continue;
    const BodyDescription& bd = description_.bodies[b];
    const Eigen::Isometry3d& X = data.X_WB_[b];
    const Eigen::Vector3d& w = data.w_WB_[b];
    const Eigen::Vector3d v_com = data.v_WBo_[b] + w.cross(X.linear() * bd.com);
    const Eigen::Matrix3d I_W = X.linear() * bd.inertia_com * X.linear().transpose();
    T += 0.5 * bd.mass * v_com.squaredNorm() + 0.5 * w.dot(I_W * w);
  }
  return T;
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
