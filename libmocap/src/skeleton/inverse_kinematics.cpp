#include "mocap/skeleton/inverse_kinematics.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "mocap/skeleton/forward_kinematics.h"

namespace mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kZeroOffsetMm = 1e-9;  // a joint no further than this from its parent

Status Invalid(const std::string& what) {
  return Status(ErrorCode::kInvalidArgument, "inverse kinematics: " + what);
}

int ChildCount(const Skeleton& skeleton, int joint) {
  int n = 0;
  for (const SkeletonJoint& j : skeleton.joints) n += j.parent == joint ? 1 : 0;
  return n;
}

const SkeletonJoint& JointAt(const Skeleton& s, int j) { return s.joints[static_cast<size_t>(j)]; }

// The chain's fixed data: the world frame of the chain root's parent (the root's position
// already placed), and each link's vector in its parent's axes (offset + translation).
struct ChainGeometry {
  Eigen::Vector3d root_position_mm;    // the chain root's world position
  Eigen::Quaterniond parent_rotation;  // world rotation of the chain root's parent's axes
  std::vector<Eigen::Vector3d> links;  // links[i]: joint i+1 (or the end) in joint i's axes
};

ChainGeometry GeometryOf(const Skeleton& skeleton, const IkChain& chain, const Pose& pose) {
  const JointFrames frames = ForwardKinematics(skeleton, pose);
  ChainGeometry g;
  const int root = chain.joints.front();
  const int parent = JointAt(skeleton, root).parent;
  g.root_position_mm = frames.positions_mm[static_cast<size_t>(root)];
  g.parent_rotation = parent < 0 ? Eigen::Quaterniond::Identity()
                                 : frames.orientations[static_cast<size_t>(parent)];
  for (size_t i = 0; i < chain.joints.size(); ++i) {
    const int next = i + 1 < chain.joints.size() ? chain.joints[i + 1] : chain.end;
    const size_t n = static_cast<size_t>(next);
    g.links.push_back(skeleton.joints[n].offset_mm + pose.translations_mm[n]);
  }
  return g;
}

// The end joint's position minus the goal (mm), from the chain's rotations (one parameter
// block of four, x y z w, per joint).
struct GoalResidual {
  const ChainGeometry* geometry;
  Eigen::Vector3d goal_mm;

  template <typename T>
  bool operator()(T const* const* rotations, T* residual) const {
    Eigen::Quaternion<T> r = geometry->parent_rotation.cast<T>();
    Eigen::Matrix<T, 3, 1> p = geometry->root_position_mm.cast<T>();
    for (size_t i = 0; i < geometry->links.size(); ++i) {
      const Eigen::Map<const Eigen::Quaternion<T>> q(rotations[i]);
      r = r * q;
      p += r * geometry->links[i].cast<T>();
    }
    for (int a = 0; a < 3; ++a) residual[a] = p[a] - T(goal_mm[a]);
    return true;
  }
};

// sqrt(weight) * L * 2 vec(captured* q): the rotation from the captured one as a vector of
// length 2 sin(theta / 2) (theta for small changes), scaled to mm.
struct ChangeResidual {
  Eigen::Quaterniond captured_conjugate;
  double scale;

  template <typename T>
  bool operator()(const T* rotation, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(rotation);
    const Eigen::Quaternion<T> d = captured_conjugate.cast<T>() * q;
    const T sign = d.w() < T(0) ? T(-2.0 * scale) : T(2.0 * scale);
    residual[0] = sign * d.x();
    residual[1] = sign * d.y();
    residual[2] = sign * d.z();
    return true;
  }
};

double AngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double d = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return 2.0 * std::acos(d) * 180.0 / kPi;
}

// One Levenberg–Marquardt solve over the chain's rotation blocks, to `tolerance` (relative
// change of the cost and of the parameters).
ceres::Solver::Summary Solve(ceres::Problem* problem, int max_iterations, double tolerance) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = max_iterations;
  o.function_tolerance = tolerance;
  o.gradient_tolerance = 1e-24;
  o.parameter_tolerance = tolerance;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  // Ceres also writes its own warnings through glog, which before InitGoogleLogging prints
  // every line at or above FLAGS_minloglevel to stderr (a rank-deficient chain, a joint on
  // its chain's root, logs one): only mocap's messages reach the user, so they are held
  // back to fatal ones for the solve, and the program's own level is put back after it.
  const int level = FLAGS_minloglevel;
  FLAGS_minloglevel = std::max(level, static_cast<int>(google::GLOG_FATAL));
  ceres::Solve(o, problem, &summary);
  FLAGS_minloglevel = level;
  return summary;
}

}  // namespace

int DefaultChainRoot(const Skeleton& skeleton, int end) {
  const int parent = JointAt(skeleton, end).parent;
  if (parent < 0) return -1;
  std::vector<int> path;  // from end's parent up to the limb's first joint
  for (int j = parent;; j = JointAt(skeleton, j).parent) {
    path.push_back(j);
    const int p = JointAt(skeleton, j).parent;
    if (p < 0 || ChildCount(skeleton, p) > 1) break;
  }
  // A first joint that sits on the branch point (no offset: CMU's LHipJoint, LeftCollar)
  // carries the trunk's bone to the limb; the limb starts below it, at the socket.
  while (path.size() > 1 && JointAt(skeleton, path.back()).offset_mm.norm() <= kZeroOffsetMm)
    path.pop_back();
  return path.back();
}

Result<IkChain> ChainFrom(const Skeleton& skeleton, int chain_root, int end) {
  const auto name = [&](int j) { return "'" + JointAt(skeleton, j).name + "'"; };
  if (chain_root == end)
    return Invalid("chain_root " + name(chain_root) + " is the joint itself; it must be above it");
  IkChain chain;
  chain.end = end;
  std::string ancestors;
  for (int j = JointAt(skeleton, end).parent; j >= 0; j = JointAt(skeleton, j).parent) {
    chain.joints.push_back(j);
    ancestors += (ancestors.empty() ? "" : ", ") + JointAt(skeleton, j).name;
    if (j == chain_root) {
      std::reverse(chain.joints.begin(), chain.joints.end());
      bool any = false;
      for (int c : chain.joints) {
        const size_t have = JointAt(skeleton, c).rotation_axes.size();
        if (have == 1 || have == 2) {
          return Invalid("joint " + name(c) + " in the chain from " + name(chain_root) + " to " +
                         name(end) + " has rotation channels for " +
                         JointAt(skeleton, c).order.Name().substr(0, have) +
                         " only; the solve turns a joint about any axis: name a chain_root "
                         "below it");
        }
        any = any || have == 3;
      }
      if (!any)
        return Invalid("no joint in the chain from " + name(chain_root) + " to " + name(end) +
                       " has rotation channels");
      return chain;
    }
  }
  return Invalid("chain_root " + name(chain_root) + " is not above " + name(end) +
                 (ancestors.empty() ? std::string(" (a root)") : " (above it: " + ancestors + ")"));
}

std::vector<std::string> ChainNames(const Skeleton& skeleton, const IkChain& chain) {
  std::vector<std::string> names;
  for (int j : chain.joints) names.push_back(JointAt(skeleton, j).name);
  return names;
}

double ChainReachMm(const Skeleton& skeleton, const IkChain& chain) {
  double reach = 0.0;
  for (size_t i = 0; i < chain.joints.size(); ++i) {
    const int next = i + 1 < chain.joints.size() ? chain.joints[i + 1] : chain.end;
    reach += JointAt(skeleton, next).offset_mm.norm();
  }
  return reach;
}

Status IkOptions::Validate() const {
  if (!(regularization_weight > 0.0 && std::isfinite(regularization_weight)))
    return Invalid("regularization_weight must be a finite number above 0");
  if (!(goal_tolerance_mm > 0.0 && std::isfinite(goal_tolerance_mm)))
    return Invalid("goal_tolerance_mm must be a finite number above 0");
  if (!(continuity_weight >= 0.0 && std::isfinite(continuity_weight)))
    return Invalid("continuity_weight must be a finite number of at least 0");
  if (max_iterations < 1) return Invalid("max_iterations must be at least 1");
  return Status::Ok();
}

namespace {

// What an IK problem is made of: the chain's rotations as parameter blocks (`blocks`, one
// quaternion per chain joint), the goal, and the weights of the changes from the captured
// and the starting rotations.
struct IkProblemParts {
  const Skeleton* skeleton;
  const IkChain* chain;
  const Pose* captured;
  const Pose* start;
  const ChainGeometry* geometry;
  Eigen::Vector3d goal_mm;
  double scale = 0.0;       // the change from the captured rotations (regularisation)
  double continuity = 0.0;  // the change from the starting ones
};

// The goal residual over every block; each block on the quaternion manifold, a joint without
// rotation channels held; with `regularise`, the change residuals too.
void BuildIkProblem(const IkProblemParts& parts, std::vector<std::array<double, 4>>* blocks,
                    bool regularise, ceres::Problem* problem) {
  auto* goal = new ceres::DynamicAutoDiffCostFunction<GoalResidual, 4>(
      new GoalResidual{parts.geometry, parts.goal_mm});
  std::vector<double*> parameters;
  for (auto& block : *blocks) {
    goal->AddParameterBlock(4);
    parameters.push_back(block.data());
  }
  goal->SetNumResiduals(3);
  problem->AddResidualBlock(goal, nullptr, parameters);
  for (size_t i = 0; i < blocks->size(); ++i) {
    double* block = (*blocks)[i].data();
    const size_t j = static_cast<size_t>(parts.chain->joints[i]);
    problem->SetManifold(block, new ceres::EigenQuaternionManifold);
    if (parts.skeleton->joints[j].rotation_axes.empty()) {
      problem->SetParameterBlockConstant(block);
      continue;
    }
    if (!regularise) continue;
    problem->AddResidualBlock(
        new ceres::AutoDiffCostFunction<ChangeResidual, 3, 4>(
            new ChangeResidual{parts.captured->rotations[j].conjugate(), parts.scale}),
        nullptr, block);
    if (parts.continuity > 0.0) {
      problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<ChangeResidual, 3, 4>(new ChangeResidual{
              parts.start->rotations[j].normalized().conjugate(), parts.continuity}),
          nullptr, block);
    }
  }
}

}  // namespace

Result<IkSolution> SolveIk(const Skeleton& skeleton, const IkChain& chain, const Pose& captured,
                           const Pose& start, const Eigen::Vector3d& goal_mm,
                           const IkOptions& options) {
  if (Status s = options.Validate(); !s.ok()) return s;
  const size_t n = skeleton.joints.size();
  if (captured.rotations.size() != n || start.rotations.size() != n ||
      captured.translations_mm.size() != n || chain.joints.empty() || chain.end < 0)
    return Invalid(
        "the poses must have one rotation and translation per joint, and the chain "
        "a joint");
  const ChainGeometry geometry = GeometryOf(skeleton, chain, captured);
  const double reach = std::max(ChainReachMm(skeleton, chain), 1.0);
  const double scale = std::sqrt(options.regularization_weight) * reach;
  const double continuity = std::sqrt(options.continuity_weight) * reach;

  // One block per chain joint: the warm start, on the captured rotation's side of S³.
  std::vector<std::array<double, 4>> blocks(chain.joints.size());
  for (size_t i = 0; i < chain.joints.size(); ++i) {
    const size_t j = static_cast<size_t>(chain.joints[i]);
    Eigen::Quaterniond q = start.rotations[j].normalized();
    if (q.dot(captured.rotations[j]) < 0.0) q.coeffs() = -q.coeffs();
    std::copy(q.coeffs().data(), q.coeffs().data() + 4, blocks[i].begin());
  }
  const IkProblemParts parts{&skeleton, &chain,  &captured, &start,
                             &geometry, goal_mm, scale,     continuity};
  const auto build = [&](ceres::Problem* problem, bool regularise) {
    BuildIkProblem(parts, &blocks, regularise, problem);
  };
  IkSolution solution;
  {
    ceres::Problem problem;
    build(&problem, true);
    const ceres::Solver::Summary summary = Solve(&problem, options.max_iterations, 1e-14);
    solution.iterations += static_cast<int>(summary.iterations.size());
    solution.solver_message = summary.message;
  }
  const auto miss = [&] {
    double r[3];
    std::vector<const double*> p;
    for (const auto& b : blocks) p.push_back(b.data());
    GoalResidual{&geometry, goal_mm}(p.data(), r);
    return Eigen::Vector3d(r[0], r[1], r[2]).norm();
  };
  if (miss() > options.goal_tolerance_mm) {
    ceres::Problem problem;
    build(&problem, false);
    const ceres::Solver::Summary summary = Solve(&problem, options.max_iterations, 1e-20);
    solution.iterations += static_cast<int>(summary.iterations.size());
    solution.solver_message = summary.message;
  }
  solution.miss_mm = miss();
  solution.pose = captured;
  for (size_t i = 0; i < chain.joints.size(); ++i) {
    const size_t j = static_cast<size_t>(chain.joints[i]);
    Eigen::Quaterniond q;
    std::copy(blocks[i].begin(), blocks[i].end(), q.coeffs().data());
    solution.pose.rotations[j] = q.normalized();
    solution.max_rotation_change_deg =
        std::max(solution.max_rotation_change_deg, AngleDeg(captured.rotations[j], q));
  }
  return solution;
}

}  // namespace mocap
