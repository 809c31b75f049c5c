// apverify model show | check | export | pairs, and apverify distance.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "model/description_export.h"
#include "model/pair_survey.h"
#include "model/robot_model.h"
#include "reports/atomic_file.h"
#include "reports/model_outputs.h"
#include "verifier/common.h"

namespace apverify::verifier {

int RunModelShow(const ModelShowOptions& o) {
  const auto model = LoadModel(o.robot);
  if (o.json)
    std::cout << reports::ModelJson(*model).dump(2) << "\n";
  else
    std::cout << reports::ModelText(*model);
  return kOk;
}

int RunModelCheck(const ModelCheckOptions& o) {
  const auto model = LoadModel(o.robot);
  std::printf("%s: ok (%d dof, %d bodies, %.1f kg, %zu collision pairs)\n",
              o.robot.robot.c_str(),
              model->num_dofs(), model->num_bodies(), model->total_mass(),
              model->collision_pairs().size());
  return kOk;
}

int RunModelExport(const ModelExportOptions& o) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(o.out).extension().string();
  if (o.urdf && ext != ".urdf")
    throw UsageError("--out = " + o.out + "; with --urdf it must name a .urdf file");
  if (!o.urdf && ext != ".yaml" && ext != ".yml")
    throw UsageError("--out = " + o.out + "; must name a .yaml file (or a .urdf with --urdf)");
  const model::RobotDescription d = model::LoadRobot(SourceOf(o.robot));
  model::RobotModel check(d);  // a description that does not build is not written
  const fs::path out(o.out);
  if (!out.parent_path().empty()) reports::MakeDirectories(out.parent_path().string());
  if (!o.urdf) {
    reports::WriteFileAtomically(o.out, model::DescriptionToYaml(d));
    std::printf("wrote %s (%s, %d dof)\n", o.out.c_str(), d.name.c_str(), check.num_dofs());
    return kOk;
  }
  // The meshes go to STEM_meshes/ next to the URDF, the SRDF to STEM.srdf.
  const std::string stem = out.stem().string();
  const model::UrdfExport x = model::DescriptionToUrdf(d, stem + "_meshes");
  const fs::path dir = out.parent_path();
  for (const auto& m : x.meshes) {
    const fs::path p = dir / m.path;
    reports::MakeDirectories(p.parent_path().string());
    reports::WriteFileAtomically(p.string(), m.content);
  }
  const fs::path srdf = dir / (stem + ".srdf");
  reports::WriteFileAtomically(srdf.string(), x.srdf);
  reports::WriteFileAtomically(o.out, x.urdf);  // last: the URDF names the others
  for (const auto& w : x.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::printf("wrote %s, %s and %zu meshes in %s (%s, %d dof)\n", o.out.c_str(),
              srdf.string().c_str(), x.meshes.size(), (dir / (stem + "_meshes")).string().c_str(),
              d.name.c_str(), check.num_dofs());
  return kOk;
}

int RunModelPairs(const ModelPairsOptions& o) {
  if (o.sample < 0) throw UsageError("--sample = " + std::to_string(o.sample) + "; must be >= 0");
  if (!(o.d0 > 0)) throw UsageError("--d0 = " + std::to_string(o.d0) + "; must be > 0");
  const auto model = LoadModel(o.robot);
  const model::PairSurvey survey = model::SurveyPairs(
      *model, o.sample, o.seed, [&](int done) { ProgressLine("sampling", done, o.sample); });
  if (o.json)
    std::cout << reports::PairsJson(*model, survey, o.seed, o.d0).dump(2) << "\n";
  else
    std::cout << reports::PairsText(*model, survey, o.seed, o.d0);
  return kOk;
}

int RunDistance(const DistanceOptions& o) {
  if (o.backend != "fast" && o.backend != "exact")
    throw UsageError("--backend = " + o.backend + "; must be fast or exact");
  const bool exact = o.backend == "exact";
  if (!(o.d0 > 0)) throw UsageError("--d0 = " + std::to_string(o.d0) + "; must be > 0");
  const auto model = LoadModel(o.robot);
  if (static_cast<int>(o.q.size()) != model->num_dofs())
    throw UsageError("--q has " + std::to_string(o.q.size()) + " values; " +
                     model->description().name + " has " + std::to_string(model->num_dofs()) +
                     " dofs");
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(o.q.data(), o.q.size());
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i]))
      throw UsageError("--q[" + std::to_string(i) + "] is not a finite number");
  auto data = model->MakeData();
  model->SetState(q, Eigen::VectorXd::Zero(q.size()), data.get());
  std::vector<Eigen::Isometry3d> X(model->num_bodies());
  for (int b = 0; b < model->num_bodies(); ++b) X[b] = model->body_pose(*data, b);
  geometry::QueryResult r;
  model->collision_world().Query(X, o.d0, exact ? geometry::Backend::kExact
                                                : geometry::Backend::kFast, &r);
  if (o.json)
    std::cout << reports::DistanceJson(*model, q, r, exact, o.d0).dump(2) << "\n";
  else
    std::cout << reports::DistanceText(*model, r, exact, o.d0);
  return kOk;
}

}  // namespace apverify::verifier
