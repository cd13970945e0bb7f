// A URDF arm as a Pinocchio model, written out as text for pinocchio_bench.cpp.
//
//   pinocchio_urdf_model ROBOT.urdf LAST_JOINT
//
// pinocchio::urdf::buildModel(path) (fixed base, mimic tags ignored), then
// pinocchio::buildReducedModel locking every joint that is not an ancestor of (or
// equal to) LAST_JOINT, at 0: the same model as tests/data/pinocchio_urdf.py builds
// in Python. Gravity is Pinocchio's default. Prints, with %.17g (round trip):
//
//   name NAME
//   gravity GX GY GZ
//   locked NAME...                     (the joints locked at 0)
//   joint NAME PARENT KIND AX AY AZ  R11 R12 R13 R21 ... R33  TX TY TZ
//         MASS CX CY CZ  IXX IXY IYY IXZ IYZ IZZ
//                                      (one line per joint, in Pinocchio's order;
//                                      KIND R or P; the placement in the parent
//                                      joint's frame; the body's mass, centre of
//                                      mass and rotational inertia about it, in the
//                                      joint's frame)
//   check Q1..QN V1..VN A1..AN TAU1..TAUN  (rnea on this model at three fixed states)
//
// Why a separate program: the wheel's libpinocchio_parsers.so builds the Model inside
// the library (Pinocchio 4.1's parsers fill a ::pinocchio::parsers::Model and the
// header copies it into the caller's model), so the caller's Model layout must be the
// library's. The library is compiled for generic x86-64; a caller compiled with
// -march=native crashed in that copy (segmentation fault in Model::operator=; likely
// another layout through Eigen's alignment, 32 bytes with AVX). This program is compiled with the wheel's flags (no -march); the timing
// program, compiled with -march=native, rebuilds the same joints and bodies from this
// text (exactly: %.17g) and checks its rnea against the `check` lines.

#include "pinocchio/algorithm/model.hpp"
#include "pinocchio/algorithm/rnea.hpp"
#include "pinocchio/multibody.hpp"
#include "pinocchio/multibody/joint.hpp"
#include "pinocchio/parsers/urdf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace
{

void put(double x)
{
  std::printf(" %.17g", x);
}

// (kind, axis) of a one-dof revolute or prismatic joint model; false otherwise.
bool kind_axis(const pinocchio::Model::JointModel & j, char & kind, Eigen::Vector3d & axis)
{
  const std::string s = j.shortname();
  const struct
  {
    const char * name;
    char kind;
    double x, y, z;
  } aligned[] = {
    {"JointModelRX", 'R', 1, 0, 0}, {"JointModelRY", 'R', 0, 1, 0}, {"JointModelRZ", 'R', 0, 0, 1},
    {"JointModelPX", 'P', 1, 0, 0}, {"JointModelPY", 'P', 0, 1, 0}, {"JointModelPZ", 'P', 0, 0, 1},
  };
  for (const auto & a : aligned)
    if (s == a.name)
    {
      kind = a.kind;
      axis = Eigen::Vector3d(a.x, a.y, a.z);
      return true;
    }
  if (s == "JointModelRevoluteUnaligned")
  {
    kind = 'R';
    axis = boost::get<pinocchio::JointModelRevoluteUnaligned>(j.toVariant()).axis;
    return true;
  }
  if (s == "JointModelPrismaticUnaligned")
  {
    kind = 'P';
    axis = boost::get<pinocchio::JointModelPrismaticUnaligned>(j.toVariant()).axis;
    return true;
  }
  return false;
}

} // namespace

int main(int argc, char ** argv)
{
  if (argc != 3)
  {
    std::cerr << "usage: " << argv[0] << " ROBOT.urdf LAST_JOINT\n";
    return 2;
  }
  pinocchio::Model full;
  pinocchio::urdf::buildModel(argv[1], full);
  const std::string last = argv[2];
  if (!full.existJointName(last))
  {
    std::cerr << argv[1] << ": no joint " << last << "\n";
    return 2;
  }
  std::vector<pinocchio::JointIndex> chain;
  for (pinocchio::JointIndex j = full.getJointId(last); j != 0; j = full.parents[j])
    chain.push_back(j);
  std::vector<pinocchio::JointIndex> locked;
  for (pinocchio::JointIndex j = 1; j < static_cast<pinocchio::JointIndex>(full.njoints); ++j)
    if (std::find(chain.begin(), chain.end(), j) == chain.end())
      locked.push_back(j);
  const pinocchio::Model model =
    pinocchio::buildReducedModel(full, locked, Eigen::VectorXd::Zero(full.nq));
  if (model.nq != model.nv)
  {
    std::cerr << "nq " << model.nq << " != nv " << model.nv << ": only revolute and prismatic joints\n";
    return 2;
  }

  std::printf("name %s\n", full.name.c_str());
  std::printf("gravity");
  for (int k = 0; k < 3; ++k)
    put(model.gravity.linear()[k]);
  std::printf("\nlocked");
  for (const pinocchio::JointIndex j : locked)
    std::printf(" %s", full.names[j].c_str());
  std::printf("\n");
  for (pinocchio::JointIndex j = 1; j < static_cast<pinocchio::JointIndex>(model.njoints); ++j)
  {
    char kind;
    Eigen::Vector3d axis;
    if (!kind_axis(model.joints[j], kind, axis))
    {
      std::cerr << "joint " << model.names[j] << ": " << model.joints[j].shortname()
                << " is not a one-dof revolute or prismatic joint\n";
      return 2;
    }
    std::printf("joint %s %s %c", model.names[j].c_str(), model.names[model.parents[j]].c_str(), kind);
    for (int k = 0; k < 3; ++k)
      put(axis[k]);
    const pinocchio::SE3 & x = model.jointPlacements[j];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        put(x.rotation()(r, c));
    for (int k = 0; k < 3; ++k)
      put(x.translation()[k]);
    const pinocchio::Inertia & y = model.inertias[j];
    put(y.mass());
    for (int k = 0; k < 3; ++k)
      put(y.lever()[k]);
    const Eigen::Matrix3d i = y.inertia().matrix();
    for (const double v : {i(0, 0), i(0, 1), i(1, 1), i(0, 2), i(1, 2), i(2, 2)})
      put(v);
    std::printf("\n");
  }
  pinocchio::Data data(model);
  const int n = model.nv;
  for (int s = 0; s < 3; ++s)
  {
    Eigen::VectorXd q(n), v(n), a(n);
    for (int k = 0; k < n; ++k)
    {
      q[k] = std::sin(1.0 + s + 0.7 * k);
      v[k] = std::cos(2.0 + s + 0.3 * k);
      a[k] = std::sin(3.0 + s + 1.1 * k);
    }
    pinocchio::rnea(model, data, q, v, a);
    std::printf("check");
    for (const Eigen::VectorXd * x : {&q, &v, &a, &data.tau})
      for (int k = 0; k < n; ++k)
        put((*x)[k]);
    std::printf("\n");
  }
  return 0;
}
