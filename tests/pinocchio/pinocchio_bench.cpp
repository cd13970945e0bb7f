// An arm in Pinocchio, side by side with dyngen: the Stanford arm or the Franka Panda.
//
// --robot stanford (the default): builds the Stanford arm as a Pinocchio model from
// its standard DH table with the numbers of Corke's Robotics Toolbox for Python 1.5.0
// (`models.DH.Stanford()`, the same as `robots::stanford::rtb_params()`).
// --robot panda --urdf PATH: the Franka Panda from its URDF (tests/data/urdf/panda.urdf):
// pinocchio::urdf::buildModel + pinocchio::buildReducedModel locking the joints past
// panda_joint7 (the fingers) at 0, as tests/data/pinocchio_urdf.py does in Python. The
// parsing runs in the helper program pinocchio_urdf_model (beside this program, or
// $DYNGEN_PIN_URDF_HELPER), compiled with the wheel's own flags: the wheel's
// libpinocchio_parsers.so fills a Model inside the library, whose layout is not that
// of this -march=native build (see pinocchio_urdf_model.cpp). This program rebuilds
// the same joints and bodies from the helper's exact text and checks its rnea against
// the helper's on three states before anything else.
//
// Then it reads the states and dyngen's generated tau, M, g, C(q, qd) qd and
// derivatives (dtau/dq, dtau/dqd; dqdd/dq, dqdd/dqd, Minv at (q, qd, tau); dg/dq)
// written by `cargo run -p dyngen-tools --bin pinocchio_states -- --robot ROBOT`
// (N joints, N from the CSV header, which must match the model), checks that
// Pinocchio agrees to 1e-9 (relative to the largest entry) on every state, and only
// then times
//   (a) numeric Pinocchio: rnea, crba (LOCAL and WORLD), computeGeneralizedGravity,
//       nonLinearEffects, computeRNEADerivatives, computeABADerivatives,
//       computeGeneralizedGravityDerivatives;
//   (b) Pinocchio's code generation (CppADCodeGen): CodeGenRNEA, CodeGenCRBA,
//       CodeGenRNEADerivatives and CodeGenABADerivatives from
//       pinocchio/codegen/cppadcg-algo.hpp, and (the wheel ships no code generator
//       for them) gravity, nonLinearEffects and the gravity derivative through small
//       CodeGenBase subclasses written here the same way. Each generated function is
//       timed through Pinocchio's evalFunction (what a Pinocchio user calls) and as
//       the raw generated C function (dlsym'd `<name>_forward_zero`, inputs
//       pre-packed).
// Codegen outputs are checked against the same values before they are timed.
//
// Usage: pinocchio_bench STATES.csv [--robot stanford | --robot panda --urdf PATH
//        [--last-joint NAME]] [--quick] [--csv OUT.csv] [--no-codegen]
//        (DYNGEN_BENCH_QUICK=1 also selects the quick mode; PIN_CG_FLAGS sets the
//        flags the generated C code is compiled with, default "-O3 -march=native").
//
// The timing method is the one of robots/benches/dynamics.rs: a ring of the 64
// states, warm-up with calibration of the batch size, then 101 (quick: 21) batches;
// the median and the minimum of ns/call over batches. Inputs and outputs pass through
// an empty asm barrier with a memory clobber, so nothing is hoisted or folded away.

#ifndef DYNGEN_NO_CODEGEN
#include "pinocchio/codegen/cppadcg.hpp"  // must come before the other Pinocchio headers
#include "pinocchio/codegen/cppadcg-algo.hpp"
#endif

#include "pinocchio/algorithm/aba-derivatives.hpp"
#include "pinocchio/algorithm/crba.hpp"
#include "pinocchio/algorithm/rnea-derivatives.hpp"
#include "pinocchio/algorithm/rnea.hpp"
#include "pinocchio/multibody.hpp"
#include "pinocchio/multibody/joint.hpp"

#include <dlfcn.h>
#include <stdio.h>

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace
{

// ---------------------------------------------------------------------------------
// The model

// One DH row plus the link's inertial data (centre of mass and inertia tensor about
// it, in DH frame i), as in the Robotics Toolbox.
struct Row
{
  bool prismatic;
  double theta, d, a, alpha; // theta: offset (revolute) / value (prismatic); d likewise
  double m;
  Vector3d com;
  Vector3d inertia_diag;
};

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// roboticstoolbox.models.DH.Stanford() (1.5.0): d1 = 0.412, d2 = 0.154, l3 = 0.0203,
// d6 = 0; joint 3 prismatic at theta = -90 deg; g0 = 9.81 along -z0.
const std::vector<Row> kStanford = {
  {false, 0.0, 0.412, 0.0, -90 * kDeg, 9.29, {0.0, 0.0175, -0.1105}, {0.276, 0.255, 0.071}},
  {false, 0.0, 0.154, 0.0, 90 * kDeg, 5.01, {0.0, -1.054, 0.0}, {0.108, 0.018, 0.100}},
  {true, -90 * kDeg, 0.0, 0.0203, 0.0, 4.25, {0.0, 0.0, -6.447}, {2.51, 2.51, 0.006}},
  {false, 0.0, 0.0, 0.0, -90 * kDeg, 1.08, {0.0, 0.092, -0.054}, {0.002, 0.001, 0.001}},
  {false, 0.0, 0.0, 0.0, 90 * kDeg, 0.630, {0.0, 0.566, 0.003}, {0.003, 0.0004, 0.0}},
  {false, 0.0, 0.0, 0.0, 0.0, 0.51, {0.0, 0.0, 1.554}, {0.013, 0.013, 0.0003}},
};
constexpr double kG0 = 9.81;

// cos and sin, exact for multiples of pi/2 (so cos(pi/2) is 0, not 6e-17).
void cos_sin(double angle, double & c, double & s)
{
  const double k = std::round(angle / (kPi / 2));
  if (std::abs(angle - k * kPi / 2) < 1e-12)
  {
    const long q = ((static_cast<long>(k) % 4) + 4) % 4;
    const double cs[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    c = cs[q][0];
    s = cs[q][1];
    return;
  }
  c = std::cos(angle);
  s = std::sin(angle);
}

// Rz(theta) Tz(d) Tx(a) Rx(alpha): rotation Rz(theta) Rx(alpha), translation
// (a cos theta, a sin theta, d).
pinocchio::SE3 dh(double theta, double d, double a, double alpha)
{
  double ct, st, ca, sa;
  cos_sin(theta, ct, st);
  cos_sin(alpha, ca, sa);
  Eigen::Matrix3d r;
  r << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca;
  return pinocchio::SE3(r, Vector3d(a * ct, a * st, d));
}

// Joint i moves about/along z_{i-1}: its Pinocchio joint frame is DH frame {i-1}
// (moved by the joint), and the constant rest of the DH transform, X_i =
// Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i) without the joint variable, places DH frame
// {i} (where the link's inertia is given, and where joint i+1 sits) in it.
pinocchio::Model stanford_model()
{
  pinocchio::Model model;
  model.name = "stanford";
  pinocchio::JointIndex parent = 0;
  pinocchio::SE3 placement = pinocchio::SE3::Identity();
  for (std::size_t i = 0; i < kStanford.size(); ++i)
  {
    const Row & r = kStanford[i];
    const std::string name = "joint" + std::to_string(i + 1);
    const pinocchio::JointIndex id =
      r.prismatic ? model.addJoint(parent, pinocchio::JointModelPZ(), placement, name)
                  : model.addJoint(parent, pinocchio::JointModelRZ(), placement, name);
    const pinocchio::SE3 x = dh(r.theta, r.d, r.a, r.alpha);
    const pinocchio::Inertia body(
      r.m, r.com,
      pinocchio::Symmetric3(
        r.inertia_diag[0], 0.0, r.inertia_diag[1], 0.0, 0.0, r.inertia_diag[2]));
    model.appendBodyToJoint(id, body, x);
    placement = x;
    parent = id;
  }
  model.gravity.linear(Vector3d(0, 0, -kG0));
  return model;
}

// The Panda (or another URDF arm): the helper's text (see pinocchio_urdf_model.cpp),
// rebuilt joint by joint. `checks` receives the helper's rnea values (q, v, a, tau).
pinocchio::Model urdf_model(const std::string & text, std::vector<std::vector<double>> & checks)
{
  pinocchio::Model model;
  std::stringstream in(text);
  std::string line;
  bool named = false, gravity = false;
  while (std::getline(in, line))
  {
    std::stringstream ls(line);
    std::string tag;
    ls >> tag;
    auto numbers = [&](std::size_t n) {
      std::vector<double> x(n);
      for (double & v : x)
        if (!(ls >> v))
          throw std::runtime_error("URDF helper: short line: " + line);
      return x;
    };
    if (tag == "name")
    {
      ls >> model.name;
      named = true;
    }
    else if (tag == "gravity")
    {
      const std::vector<double> g = numbers(3);
      model.gravity.linear(Vector3d(g[0], g[1], g[2]));
      gravity = true;
    }
    else if (tag == "locked")
      std::cout << "URDF joints locked at 0 (buildReducedModel):" << line.substr(6) << "\n";
    else if (tag == "joint")
    {
      std::string name, parent;
      char kind;
      ls >> name >> parent >> kind;
      const std::vector<double> x = numbers(3 + 9 + 3 + 1 + 3 + 6);
      if (!model.existJointName(parent))
        throw std::runtime_error("URDF helper: joint " + name + ": unknown parent " + parent);
      const Vector3d axis(x[0], x[1], x[2]);
      Eigen::Matrix3d r;
      r << x[3], x[4], x[5], x[6], x[7], x[8], x[9], x[10], x[11];
      const pinocchio::SE3 placement(r, Vector3d(x[12], x[13], x[14]));
      const pinocchio::JointIndex p = model.getJointId(parent);
      pinocchio::JointIndex id;
      if (kind == 'R' && axis == Vector3d::UnitX())
        id = model.addJoint(p, pinocchio::JointModelRX(), placement, name);
      else if (kind == 'R' && axis == Vector3d::UnitY())
        id = model.addJoint(p, pinocchio::JointModelRY(), placement, name);
      else if (kind == 'R' && axis == Vector3d::UnitZ())
        id = model.addJoint(p, pinocchio::JointModelRZ(), placement, name);
      else if (kind == 'R')
        id = model.addJoint(p, pinocchio::JointModelRevoluteUnaligned(axis), placement, name);
      else if (kind == 'P' && axis == Vector3d::UnitX())
        id = model.addJoint(p, pinocchio::JointModelPX(), placement, name);
      else if (kind == 'P' && axis == Vector3d::UnitY())
        id = model.addJoint(p, pinocchio::JointModelPY(), placement, name);
      else if (kind == 'P' && axis == Vector3d::UnitZ())
        id = model.addJoint(p, pinocchio::JointModelPZ(), placement, name);
      else if (kind == 'P')
        id = model.addJoint(p, pinocchio::JointModelPrismaticUnaligned(axis), placement, name);
      else
        throw std::runtime_error("URDF helper: joint " + name + ": unknown kind");
      const pinocchio::Inertia body(
        x[15], Vector3d(x[16], x[17], x[18]),
        pinocchio::Symmetric3(x[19], x[20], x[21], x[22], x[23], x[24]));
      model.appendBodyToJoint(id, body, pinocchio::SE3::Identity());
    }
    else if (tag == "check")
      checks.push_back({});
    if (tag == "check")
    {
      double v;
      while (ls >> v)
        checks.back().push_back(v);
    }
  }
  if (!named || !gravity || model.nv == 0)
    throw std::runtime_error("URDF helper: incomplete output");
  return model;
}

// Runs the helper on the URDF and returns its standard output.
std::string run_urdf_helper(const std::string & helper, const std::string & urdf, const std::string & last)
{
  const std::string cmd = "'" + helper + "' '" + urdf + "' '" + last + "'";
  FILE * f = popen(cmd.c_str(), "r");
  if (!f)
    throw std::runtime_error("cannot run " + cmd);
  std::string text;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0)
    text.append(buf, n);
  if (pclose(f) != 0)
    throw std::runtime_error(cmd + " failed");
  return text;
}

// ---------------------------------------------------------------------------------
// The states and dyngen's values

struct State
{
  VectorXd q, v, a;   // the state
  VectorXd tau, g, c; // dyngen: inverse_dynamics, gravity, coriolis_vector
  MatrixXd m;         // dyngen: mass_matrix
  // dyngen's derivatives: inverse_dynamics_derivatives at (q, v, a); the fields of
  // forward_dynamics_derivatives at (q, v, tau) (so its qdd is a); gravity_derivative.
  MatrixXd dtau_dq, dtau_dv, dqdd_dq, dqdd_dv, minv, dg_dq;
  // packed inputs (q, v, a), (q, v) and (q, v, tau) for raw codegen calls
  VectorXd x_rnea, x_nle, x_aba;
};

// N, the number of joints, is the number of columns q1, q2, ... in the header.
std::vector<State> read_states(const std::string & path, int & n_joints)
{
  std::ifstream in(path);
  if (!in)
  {
    std::cerr << "cannot open " << path << "\n";
    std::exit(2);
  }
  auto split = [](const std::string & line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
      cells.push_back(cell);
    return cells;
  };
  // Columns are found by their header names (see pinocchio_states.rs).
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::size_t> column;
  {
    const std::vector<std::string> names = split(line);
    for (std::size_t k = 0; k < names.size(); ++k)
      column[names[k]] = k;
  }
  auto at = [&](const std::string & name) {
    const auto it = column.find(name);
    if (it == column.end())
    {
      std::cerr << path << ": no column " << name
                << " (written by an older pinocchio_states? rerun run.sh)\n";
      std::exit(2);
    }
    return it->second;
  };
  int n = 0;
  while (column.count("q" + std::to_string(n + 1)))
    ++n;
  if (n == 0 || n > 9)
  {
    std::cerr << path << ": " << n << " joints (columns q1, q2, ...): expected 1 to 9\n";
    std::exit(2);
  }
  n_joints = n;
  std::vector<State> states;
  while (std::getline(in, line))
  {
    if (line.empty())
      continue;
    std::vector<double> v;
    for (const std::string & cell : split(line))
      v.push_back(std::strtod(cell.c_str(), nullptr));
    if (v.size() != column.size())
    {
      std::cerr << path << ": a line has " << v.size() << " columns, the header " << column.size()
                << "\n";
      std::exit(2);
    }
    // NAME1..NAMEN, and NAME11, NAME12, ..., NAMENN (row-major; N <= 9).
    auto vec = [&](const std::string & name) {
      VectorXd x(n);
      for (int i = 0; i < n; ++i)
        x[i] = v[at(name + std::to_string(i + 1))];
      return x;
    };
    auto mat = [&](const std::string & name) {
      MatrixXd x(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          x(i, j) = v[at(name + std::to_string(i + 1) + std::to_string(j + 1))];
      return x;
    };
    State s;
    s.q = vec("q");
    s.v = vec("qd");
    s.a = vec("qdd");
    s.tau = vec("tau");
    s.g = vec("g");
    s.c = vec("c");
    s.m = mat("M");
    s.dtau_dq = mat("dtau_dq");
    s.dtau_dv = mat("dtau_dqd");
    s.dqdd_dq = mat("dqdd_dq");
    s.dqdd_dv = mat("dqdd_dqd");
    s.minv = mat("Minv");
    s.dg_dq = mat("dg_dq");
    s.x_rnea.resize(3 * n);
    s.x_rnea << s.q, s.v, s.a;
    s.x_nle.resize(2 * n);
    s.x_nle << s.q, s.v;
    s.x_aba.resize(3 * n);
    s.x_aba << s.q, s.v, s.tau;
    states.push_back(s);
  }
  return states;
}

// max |x - y| / max |y|.
double rel_err(const MatrixXd & x, const MatrixXd & y)
{
  return (x - y).cwiseAbs().maxCoeff() / std::max(y.cwiseAbs().maxCoeff(), 1e-300);
}

MatrixXd symmetric(const MatrixXd & upper)
{
  MatrixXd m = upper;
  m.triangularView<Eigen::StrictlyLower>() = m.transpose().triangularView<Eigen::StrictlyLower>();
  return m;
}

// The k-th n x n block of a generated output vector (row-major, as the generators pack
// their matrices).
MatrixXd block_rm(const VectorXd & y, int k, int n)
{
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
    y.data() + n * n * k, n, n);
}

constexpr double kTolerance = 1e-9;

// ---------------------------------------------------------------------------------
// Timing

template<class T>
inline void escape(T * p)
{
  asm volatile("" : : "g"(p) : "memory");
}

struct Config
{
  bool quick = false;
  double warmup_s = 0.3, batch_s = 2e-3;
  int batches = 101;
};

struct Timing
{
  double median_ns, min_ns;
};

template<class F>
Timing time_fn(const Config & cfg, const std::vector<State> & ring, F && f)
{
  using clock = std::chrono::steady_clock;
  const std::size_t n = ring.size();
  auto run = [&](long calls) {
    const auto start = clock::now();
    std::size_t k = 0;
    for (long i = 0; i < calls; ++i)
    {
      const State * s = &ring[k];
      escape(s);
      f(*s);
      k = (k + 1 == n) ? 0 : k + 1;
    }
    return std::chrono::duration<double>(clock::now() - start).count();
  };
  const auto warm_start = clock::now();
  long calls = 1;
  for (;;)
  {
    const double t = run(calls);
    if (t < cfg.batch_s)
    {
      const double grow = std::clamp(cfg.batch_s / std::max(t, 1e-9), 1.5, 10.0);
      calls = static_cast<long>(std::ceil(calls * grow));
    }
    else if (std::chrono::duration<double>(clock::now() - warm_start).count() >= cfg.warmup_s)
      break;
  }
  std::vector<double> per_call;
  for (int b = 0; b < cfg.batches; ++b)
    per_call.push_back(run(calls) * 1e9 / calls);
  std::sort(per_call.begin(), per_call.end());
  return {per_call[per_call.size() / 2], per_call.front()};
}

struct Result
{
  std::string function;       // dyngen's name of the same quantity
  std::string implementation; // pinocchio_numeric, pinocchio_codegen, pinocchio_codegen_raw
  std::string what;           // the Pinocchio call
  Timing t;
  double err;                 // worst relative difference to dyngen over the states
};

// ---------------------------------------------------------------------------------
// Code generation

#ifndef DYNGEN_NO_CODEGEN
typedef pinocchio::CodeGenBase<double> CGBase;

// computeGeneralizedGravity(q): the wheel's code-generator-algo.hxx has no generator
// for it, so here is one written like CodeGenRNEA.
struct CodeGenGravity : CGBase
{
  explicit CodeGenGravity(const pinocchio::Model & model)
  : CGBase(model, model.nq, model.nv, "gravity", "cg_gravity_eval")
  {
  }
  void buildMap() override
  {
    CppAD::Independent(ad_X);
    ADConfigVectorType q = ad_X.segment(0, ad_model.nq);
    pinocchio::computeGeneralizedGravity(ad_model, ad_data, q);
    ad_Y = ad_data.g;
    ad_fun.Dependent(ad_X, ad_Y);
    ad_fun.optimize("no_compare_op");
  }
};

// nonLinearEffects(q, v) = C(q, v) v + g(q), likewise.
struct CodeGenNLE : CGBase
{
  explicit CodeGenNLE(const pinocchio::Model & model)
  : CGBase(model, model.nq + model.nv, model.nv, "nle", "cg_nle_eval")
  {
  }
  void buildMap() override
  {
    CppAD::Independent(ad_X);
    ADConfigVectorType q = ad_X.segment(0, ad_model.nq);
    ADTangentVectorType v = ad_X.segment(ad_model.nq, ad_model.nv);
    pinocchio::nonLinearEffects(ad_model, ad_data, q, v);
    ad_Y = ad_data.nle;
    ad_fun.Dependent(ad_X, ad_Y);
    ad_fun.optimize("no_compare_op");
  }
};

// computeGeneralizedGravityDerivatives(q): dg/dq, N x N entries row-major; likewise no
// generator in the wheel.
struct CodeGenGravityDerivatives : CGBase
{
  typedef Eigen::Matrix<ADScalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> RowADMatrixXs;

  explicit CodeGenGravityDerivatives(const pinocchio::Model & model)
  : CGBase(model, model.nq, model.nv * model.nv, "partial_gravity", "cg_partial_gravity_eval")
  {
  }
  void buildMap() override
  {
    CppAD::Independent(ad_X);
    ADConfigVectorType q = ad_X.segment(0, ad_model.nq);
    ADMatrixXs g_q = ADMatrixXs::Zero(ad_model.nv, ad_model.nv);
    pinocchio::computeGeneralizedGravityDerivatives(ad_model, ad_data, q, g_q);
    Eigen::Map<RowADMatrixXs>(ad_Y.data(), ad_model.nv, ad_model.nv) = g_q;
    ad_fun.Dependent(ad_X, ad_Y);
    ad_fun.optimize("no_compare_op");
  }
};

// Gives access to what the generators keep protected: the output vector, and
// compilation with our own flags (compileLib only replaces the first flag).
template<class CG>
struct Generated : CG
{
  typedef void (*Raw)(double const * const *, double * const *, LangCAtomicFun);

  explicit Generated(const pinocchio::Model & model)
  : CG(model)
  {
    this->build_jacobian = false; // only the function itself is timed
  }

  void build(const std::vector<std::string> & flags)
  {
    this->initLib();
    CppAD::cg::GccCompiler<double> compiler("/usr/bin/gcc");
    compiler.setCompileFlags(flags);
    this->dynamicLibManager_ptr->createDynamicLibrary(compiler, false);
    this->loadLib(false);
    // The raw C function, straight from the library.
    const std::string lib = this->dynamicLibManager_ptr->getLibraryName()
                            + CppAD::cg::system::SystemInfo<>::DYNAMIC_LIB_EXTENSION;
    handle = dlopen(lib.c_str(), RTLD_NOW);
    if (!handle)
      throw std::runtime_error("dlopen " + lib + ": " + dlerror());
    const std::string sym = this->function_name + "_forward_zero";
    raw = reinterpret_cast<Raw>(dlsym(handle, sym.c_str()));
    if (!raw)
      throw std::runtime_error("dlsym " + sym + " in " + lib);
    out.resize(this->getOutputDimension());
  }

  const VectorXd & y() const
  {
    return this->CGBase::y;
  }

  // CodeGenRNEADerivatives' and CodeGenABADerivatives' matrices as evalFunction leaves
  // them (instantiated only for those).
  const MatrixXd & rnea_dq() const
  {
    return this->dtau_dq;
  }
  const MatrixXd & rnea_dv() const
  {
    return this->dtau_dv;
  }
  const MatrixXd & rnea_da() const
  {
    return this->dtau_da;
  }
  const MatrixXd & aba_dq() const
  {
    return this->dddq_dq;
  }
  const MatrixXd & aba_dv() const
  {
    return this->dddq_dv;
  }
  const MatrixXd & aba_dtau() const
  {
    return this->dddq_dtau;
  }

  // One raw call: inputs x, outputs into `out`.
  inline void call_raw(const double * x)
  {
    const double * in[1] = {x};
    double * o[1] = {out.data()};
    LangCAtomicFun atomic{};
    raw(in, o, atomic);
  }

  void * handle = nullptr;
  Raw raw = nullptr;
  VectorXd out;
};

std::vector<std::string> split_flags(const std::string & s)
{
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string w;
  while (ss >> w)
    out.push_back(w);
  return out;
}
#endif

} // namespace

int main(int argc, char ** argv)
{
  if (argc < 2)
  {
    std::cerr << "usage: " << argv[0]
              << " STATES.csv [--robot stanford | --robot panda --urdf PATH [--last-joint NAME]]"
                 " [--quick] [--csv OUT.csv] [--no-codegen]\n";
    return 2;
  }
  Config cfg;
  std::string csv_out;
  bool codegen = true;
  std::string robot = "stanford", urdf, last_joint = "panda_joint7";
  if (const char * e = std::getenv("DYNGEN_BENCH_QUICK"))
    cfg.quick = *e && std::string(e) != "0";
  for (int i = 2; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--quick")
      cfg.quick = true;
    else if (a == "--csv" && i + 1 < argc)
      csv_out = argv[++i];
    else if (a == "--no-codegen")
      codegen = false;
    else if (a == "--robot" && i + 1 < argc)
      robot = argv[++i];
    else if (a == "--urdf" && i + 1 < argc)
      urdf = argv[++i];
    else if (a == "--last-joint" && i + 1 < argc)
      last_joint = argv[++i];
    else
    {
      std::cerr << "unknown argument " << a << "\n";
      return 2;
    }
  }
  std::transform(robot.begin(), robot.end(), robot.begin(), [](unsigned char c) { return std::tolower(c); });
  if (robot != "stanford" && robot != "panda")
  {
    std::cerr << "--robot: stanford or panda, not " << robot << "\n";
    return 2;
  }
  if (robot == "panda" && urdf.empty())
  {
    std::cerr << "--robot panda needs --urdf PATH (tests/data/urdf/panda.urdf)\n";
    return 2;
  }
  if (cfg.quick)
  {
    cfg.warmup_s = 0.02;
    cfg.batch_s = 5e-4;
    cfg.batches = 21;
  }

  int n = 0;
  const std::vector<State> states = read_states(argv[1], n);
  // The robot's name in the CSV: dyngen's (robots::Stanford, robots::PandaUrdf), so
  // compare.py joins the two sides on it.
  const std::string robot_csv = robot == "panda" ? "PandaUrdf" : "Stanford";
  pinocchio::Model model;
  std::vector<std::vector<double>> urdf_checks;
  if (robot == "panda")
  {
    std::string helper;
    if (const char * e = std::getenv("DYNGEN_PIN_URDF_HELPER"))
      helper = e;
    else
    {
      const std::string self = argv[0];
      const std::size_t slash = self.rfind('/');
      helper = (slash == std::string::npos ? std::string(".") : self.substr(0, slash)) + "/pinocchio_urdf_model";
    }
    try
    {
      model = urdf_model(run_urdf_helper(helper, urdf, last_joint), urdf_checks);
    }
    catch (const std::exception & e)
    {
      std::cerr << e.what() << "\n";
      return 2;
    }
    // library names: cg_<fn>_eval_<model.name> (CodeGenBase appends the model's name)
    model.name = "panda";
  }
  else
    model = stanford_model();
  if (model.nv != n || model.nq != n)
  {
    std::cerr << argv[1] << " has " << n << " joints, the " << robot << " model " << model.nv << "\n";
    return 2;
  }
  pinocchio::Data data(model);
  if (robot == "panda")
  {
    std::cout << "# Pinocchio " << PINOCCHIO_VERSION << " vs dyngen: Franka Panda from " << urdf
              << " (pinocchio::urdf::buildModel + buildReducedModel up to " << last_joint << ", "
              << n << " joints; dyngen: robots::PandaUrdf), " << states.size() << " states from "
              << argv[1] << "\n\n";
    // The rebuilt model against the parsed one (the helper's rnea on three states).
    double e = 0;
    for (const std::vector<double> & c : urdf_checks)
    {
      if (c.size() != static_cast<std::size_t>(4 * n))
      {
        std::cerr << "URDF helper: a check line has " << c.size() << " numbers\n";
        return 2;
      }
      const Eigen::Map<const VectorXd> q(c.data(), n), v(c.data() + n, n), a(c.data() + 2 * n, n),
        tau(c.data() + 3 * n, n);
      pinocchio::rnea(model, data, q, v, a);
      e = std::max(e, rel_err(data.tau, tau));
    }
    std::cout << "Rebuilt model vs the parsed one (rnea on " << urdf_checks.size()
              << " states, max relative difference): " << e << "\n\n";
    if (urdf_checks.empty() || !(e <= 1e-12))
    {
      std::cout << "FAILED: the rebuilt URDF model differs from the parsed one; nothing timed.\n";
      return 1;
    }
  }
  else
    std::cout << "# Pinocchio " << PINOCCHIO_VERSION << " vs dyngen: Stanford arm (RTB parameters), "
              << states.size() << " states from " << argv[1] << "\n\n";
  std::cout << "mode: " << (cfg.quick ? "quick" : "full") << " (" << cfg.batches << " batches of ~"
            << cfg.batch_s * 1e3 << " ms after a " << cfg.warmup_s * 1e3 << " ms warm-up)\n\n";

  // ---- check numeric Pinocchio against dyngen's generated values
  double e_rnea = 0, e_crba_local = 0, e_crba_world = 0, e_g = 0, e_nle = 0;
  for (const State & s : states)
  {
    pinocchio::rnea(model, data, s.q, s.v, s.a);
    e_rnea = std::max(e_rnea, rel_err(data.tau, s.tau));
    data.M.setZero();
    pinocchio::crba(model, data, s.q, pinocchio::Convention::LOCAL);
    e_crba_local = std::max(e_crba_local, rel_err(symmetric(data.M), s.m));
    data.M.setZero();
    pinocchio::crba(model, data, s.q, pinocchio::Convention::WORLD);
    e_crba_world = std::max(e_crba_world, rel_err(symmetric(data.M), s.m));
    pinocchio::computeGeneralizedGravity(model, data, s.q);
    e_g = std::max(e_g, rel_err(data.g, s.g));
    pinocchio::nonLinearEffects(model, data, s.q, s.v);
    e_nle = std::max(e_nle, rel_err(data.nle, s.c + s.g));
  }
  // The derivatives. data and g_q are reused across the states without zeroing, as in
  // the timing loops below (computeGeneralizedGravityDerivatives wants g_q zeroed once).
  double e_drnea_dq = 0, e_drnea_dv = 0, e_drnea_tau = 0;
  double e_daba_dq = 0, e_daba_dv = 0, e_daba_minv = 0, e_daba_ddq = 0, e_dg = 0;
  MatrixXd g_q = MatrixXd::Zero(model.nv, model.nv);
  for (const State & s : states)
  {
    pinocchio::computeRNEADerivatives(model, data, s.q, s.v, s.a);
    e_drnea_dq = std::max(e_drnea_dq, rel_err(data.dtau_dq, s.dtau_dq));
    e_drnea_dv = std::max(e_drnea_dv, rel_err(data.dtau_dv, s.dtau_dv));
    e_drnea_tau = std::max(e_drnea_tau, rel_err(data.tau, s.tau));
    pinocchio::computeABADerivatives(model, data, s.q, s.v, s.tau);
    e_daba_dq = std::max(e_daba_dq, rel_err(data.ddq_dq, s.dqdd_dq));
    e_daba_dv = std::max(e_daba_dv, rel_err(data.ddq_dv, s.dqdd_dv));
    e_daba_minv = std::max(e_daba_minv, rel_err(symmetric(data.Minv), s.minv));
    e_daba_ddq = std::max(e_daba_ddq, rel_err(data.ddq, s.a));
    pinocchio::computeGeneralizedGravityDerivatives(model, data, s.q, g_q);
    e_dg = std::max(e_dg, rel_err(g_q, s.dg_dq));
  }
  const double e_drnea = std::max({e_drnea_dq, e_drnea_dv, e_drnea_tau});
  const double e_daba = std::max({e_daba_dq, e_daba_dv, e_daba_minv, e_daba_ddq});
  std::cout << "Agreement with dyngen's generated values (max relative difference over the states):\n"
            << "  rnea vs inverse_dynamics:                         " << e_rnea << "\n"
            << "  crba (LOCAL) vs mass_matrix:                      " << e_crba_local << "\n"
            << "  crba (WORLD) vs mass_matrix:                      " << e_crba_world << "\n"
            << "  computeGeneralizedGravity vs gravity:             " << e_g << "\n"
            << "  nonLinearEffects vs coriolis_vector + gravity:    " << e_nle << "\n"
            << "  computeRNEADerivatives vs inverse_dynamics_derivatives:\n"
            << "    dtau_dq vs dtau/dq:                             " << e_drnea_dq << "\n"
            << "    dtau_dv vs dtau/dqd:                            " << e_drnea_dv << "\n"
            << "    tau vs inverse_dynamics:                        " << e_drnea_tau << "\n"
            << "  computeABADerivatives vs forward_dynamics_derivatives:\n"
            << "    ddq_dq vs dqdd_dq:                              " << e_daba_dq << "\n"
            << "    ddq_dv vs dqdd_dqd:                             " << e_daba_dv << "\n"
            << "    Minv (symmetrised) vs dqdd_dtau:                " << e_daba_minv << "\n"
            << "    ddq vs the state's qdd:                         " << e_daba_ddq << "\n"
            << "  computeGeneralizedGravityDerivatives vs gravity_derivative: " << e_dg << "\n";
  const double e_max =
    std::max({e_rnea, e_crba_local, e_crba_world, e_g, e_nle, e_drnea, e_daba, e_dg});
  if (!(e_max <= kTolerance))
  {
    std::cout << "FAILED: numeric Pinocchio and dyngen differ by " << e_max << " > " << kTolerance
              << "; nothing timed.\n";
    return 1;
  }
  std::cout << "  all within " << kTolerance << "\n\n";

  // ---- time numeric Pinocchio
  std::vector<Result> results;
  results.push_back({"inverse_dynamics", "pinocchio_numeric", "rnea",
                     time_fn(cfg, states,
                             [&](const State & s) {
                               pinocchio::rnea(model, data, s.q, s.v, s.a);
                               escape(data.tau.data());
                             }),
                     e_rnea});
  results.push_back({"mass_matrix", "pinocchio_numeric", "crba (LOCAL, upper triangle)",
                     time_fn(cfg, states,
                             [&](const State & s) {
                               pinocchio::crba(model, data, s.q, pinocchio::Convention::LOCAL);
                               escape(data.M.data());
                             }),
                     e_crba_local});
  results.push_back({"mass_matrix", "pinocchio_numeric", "crba (WORLD, upper triangle)",
                     time_fn(cfg, states,
                             [&](const State & s) {
                               pinocchio::crba(model, data, s.q, pinocchio::Convention::WORLD);
                               escape(data.M.data());
                             }),
                     e_crba_world});
  results.push_back({"gravity", "pinocchio_numeric", "computeGeneralizedGravity",
                     time_fn(cfg, states,
                             [&](const State & s) {
                               pinocchio::computeGeneralizedGravity(model, data, s.q);
                               escape(data.g.data());
                             }),
                     e_g});
  results.push_back({"coriolis_vector + gravity", "pinocchio_numeric", "nonLinearEffects",
                     time_fn(cfg, states,
                             [&](const State & s) {
                               pinocchio::nonLinearEffects(model, data, s.q, s.v);
                               escape(data.nle.data());
                             }),
                     e_nle});
  results.push_back({"inverse_dynamics_derivatives", "pinocchio_numeric",
                     "computeRNEADerivatives (also tau, dtau/da = M upper)",
                     time_fn(cfg, states,
                             [&](const State & s) {
                               pinocchio::computeRNEADerivatives(model, data, s.q, s.v, s.a);
                               escape(data.dtau_dq.data());
                               escape(data.dtau_dv.data());
                             }),
                     e_drnea});
  results.push_back({"forward_dynamics_derivatives", "pinocchio_numeric",
                     "computeABADerivatives (also ddq; Minv)",
                     time_fn(cfg, states,
                             [&](const State & s) {
                               pinocchio::computeABADerivatives(model, data, s.q, s.v, s.tau);
                               escape(data.ddq_dq.data());
                               escape(data.ddq_dv.data());
                               escape(data.Minv.data());
                             }),
                     e_daba});
  results.push_back({"gravity_derivative", "pinocchio_numeric", "computeGeneralizedGravityDerivatives",
                     time_fn(cfg, states,
                             [&](const State & s) {
                               pinocchio::computeGeneralizedGravityDerivatives(model, data, s.q, g_q);
                               escape(g_q.data());
                             }),
                     e_dg});

  // ---- code generation
  std::string codegen_note;
#ifdef DYNGEN_NO_CODEGEN
  codegen = false;
  codegen_note = "built without code generation (DYNGEN_NO_CODEGEN)";
#else
  if (codegen)
  {
    const char * fl = std::getenv("PIN_CG_FLAGS");
    const std::vector<std::string> flags = split_flags(fl && *fl ? fl : "-O3 -march=native");
    std::string flag_text;
    for (const auto & f : flags)
      flag_text += (flag_text.empty() ? "" : " ") + f;
    try
    {
      std::cout << "Code generation (CppADCodeGen; generated C compiled by /usr/bin/gcc " << flag_text
                << ") ..." << std::endl;
      const auto t0 = std::chrono::steady_clock::now();
      Generated<pinocchio::CodeGenRNEA<double>> cg_rnea(model);
      cg_rnea.build(flags);
      Generated<pinocchio::CodeGenCRBA<double>> cg_crba(model);
      cg_crba.build(flags);
      Generated<CodeGenGravity> cg_g(model);
      cg_g.build(flags);
      Generated<CodeGenNLE> cg_nle(model);
      cg_nle.build(flags);
      Generated<pinocchio::CodeGenRNEADerivatives<double>> cg_drnea(model);
      cg_drnea.build(flags);
      Generated<pinocchio::CodeGenABADerivatives<double>> cg_daba(model);
      cg_daba.build(flags);
      Generated<CodeGenGravityDerivatives> cg_dg(model);
      cg_dg.build(flags);
      std::cout << "  generated and compiled 7 functions in "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";

      // Check every generated function (both call paths) against dyngen.
      double c_rnea = 0, c_crba = 0, c_g = 0, c_nle = 0, c_drnea = 0, c_daba = 0, c_dg = 0;
      for (const State & s : states)
      {
        cg_rnea.evalFunction(s.q, s.v, s.a);
        cg_rnea.call_raw(s.x_rnea.data());
        c_rnea = std::max({c_rnea, rel_err(cg_rnea.y(), s.tau), rel_err(cg_rnea.out, s.tau)});
        cg_crba.M.setZero();
        cg_crba.evalFunction(s.q);
        c_crba = std::max(c_crba, rel_err(symmetric(cg_crba.M), s.m));
        cg_crba.call_raw(s.q.data());
        MatrixXd m_raw = MatrixXd::Zero(n, n);
        for (int i = 0, k = 0; i < n; ++i)
          for (int j = i; j < n; ++j)
            m_raw(i, j) = cg_crba.out[k++];
        c_crba = std::max(c_crba, rel_err(symmetric(m_raw), s.m));
        cg_g.evalFunction(s.q);
        cg_g.call_raw(s.q.data());
        c_g = std::max({c_g, rel_err(cg_g.y(), s.g), rel_err(cg_g.out, s.g)});
        cg_nle.evalFunction(s.x_nle);
        cg_nle.call_raw(s.x_nle.data());
        c_nle = std::max({c_nle, rel_err(cg_nle.y(), s.c + s.g), rel_err(cg_nle.out, s.c + s.g)});
        // Derivatives: the members evalFunction fills, and the raw output (row-major
        // blocks dtau_dq, dtau_dv, dtau_da / ddq_dq, ddq_dv, Minv).
        cg_drnea.evalFunction(s.q, s.v, s.a);
        cg_drnea.call_raw(s.x_rnea.data());
        c_drnea = std::max({c_drnea, rel_err(cg_drnea.rnea_dq(), s.dtau_dq),
                            rel_err(cg_drnea.rnea_dv(), s.dtau_dv),
                            rel_err(symmetric(cg_drnea.rnea_da()), s.m),
                            rel_err(block_rm(cg_drnea.out, 0, n), s.dtau_dq),
                            rel_err(block_rm(cg_drnea.out, 1, n), s.dtau_dv),
                            rel_err(symmetric(block_rm(cg_drnea.out, 2, n)), s.m)});
        cg_daba.evalFunction(s.q, s.v, s.tau);
        cg_daba.call_raw(s.x_aba.data());
        c_daba = std::max({c_daba, rel_err(cg_daba.aba_dq(), s.dqdd_dq),
                           rel_err(cg_daba.aba_dv(), s.dqdd_dv),
                           rel_err(symmetric(cg_daba.aba_dtau()), s.minv),
                           rel_err(block_rm(cg_daba.out, 0, n), s.dqdd_dq),
                           rel_err(block_rm(cg_daba.out, 1, n), s.dqdd_dv),
                           rel_err(symmetric(block_rm(cg_daba.out, 2, n)), s.minv)});
        cg_dg.evalFunction(s.q);
        cg_dg.call_raw(s.q.data());
        c_dg = std::max({c_dg, rel_err(block_rm(cg_dg.y(), 0, n), s.dg_dq),
                         rel_err(block_rm(cg_dg.out, 0, n), s.dg_dq)});
      }
      std::cout << "  agreement with dyngen: rnea " << c_rnea << ", crba " << c_crba << ", gravity " << c_g
                << ", nle " << c_nle << ",\n"
                << "    rnea derivatives (dtau/dq, dtau/dqd, M) " << c_drnea
                << ", aba derivatives (dqdd/dq, dqdd/dqd, Minv) " << c_daba << ", gravity derivative "
                << c_dg << "\n\n";
      const double c_max = std::max({c_rnea, c_crba, c_g, c_nle, c_drnea, c_daba, c_dg});
      if (!(c_max <= kTolerance))
      {
        std::cout << "FAILED: Pinocchio codegen and dyngen differ by " << c_max << " > " << kTolerance
                  << "; codegen not timed.\n";
        return 1;
      }

      results.push_back({"inverse_dynamics", "pinocchio_codegen", "CodeGenRNEA::evalFunction(q, v, a)",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_rnea.evalFunction(s.q, s.v, s.a);
                                   escape(cg_rnea.y().data());
                                 }),
                         c_rnea});
      results.push_back({"inverse_dynamics", "pinocchio_codegen_raw", "generated rnea_forward_zero",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_rnea.call_raw(s.x_rnea.data());
                                   escape(cg_rnea.out.data());
                                 }),
                         c_rnea});
      results.push_back({"mass_matrix", "pinocchio_codegen", "CodeGenCRBA::evalFunction(q) (upper triangle)",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_crba.evalFunction(s.q);
                                   escape(cg_crba.M.data());
                                 }),
                         c_crba});
      results.push_back({"mass_matrix", "pinocchio_codegen_raw", "generated crba_forward_zero (" + std::to_string(n * (n + 1) / 2) + " entries)",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_crba.call_raw(s.q.data());
                                   escape(cg_crba.out.data());
                                 }),
                         c_crba});
      results.push_back({"gravity", "pinocchio_codegen", "CodeGenGravity::evalFunction(q) (ours)",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_g.evalFunction(s.q);
                                   escape(cg_g.y().data());
                                 }),
                         c_g});
      results.push_back({"gravity", "pinocchio_codegen_raw", "generated gravity_forward_zero",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_g.call_raw(s.q.data());
                                   escape(cg_g.out.data());
                                 }),
                         c_g});
      results.push_back({"coriolis_vector + gravity", "pinocchio_codegen", "CodeGenNLE::evalFunction(x) (ours)",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_nle.evalFunction(s.x_nle);
                                   escape(cg_nle.y().data());
                                 }),
                         c_nle});
      results.push_back({"coriolis_vector + gravity", "pinocchio_codegen_raw", "generated nle_forward_zero",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_nle.call_raw(s.x_nle.data());
                                   escape(cg_nle.out.data());
                                 }),
                         c_nle});
      results.push_back({"inverse_dynamics_derivatives", "pinocchio_codegen",
                         "CodeGenRNEADerivatives::evalFunction(q, v, a) (also dtau/da)",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_drnea.evalFunction(s.q, s.v, s.a);
                                   escape(cg_drnea.rnea_dq().data());
                                   escape(cg_drnea.rnea_dv().data());
                                 }),
                         c_drnea});
      results.push_back({"inverse_dynamics_derivatives", "pinocchio_codegen_raw",
                         "generated partial_rnea_forward_zero (" + std::to_string(3 * n * n) + " entries)",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_drnea.call_raw(s.x_rnea.data());
                                   escape(cg_drnea.out.data());
                                 }),
                         c_drnea});
      results.push_back({"forward_dynamics_derivatives", "pinocchio_codegen",
                         "CodeGenABADerivatives::evalFunction(q, v, tau) (no ddq)",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_daba.evalFunction(s.q, s.v, s.tau);
                                   escape(cg_daba.aba_dq().data());
                                   escape(cg_daba.aba_dv().data());
                                   escape(cg_daba.aba_dtau().data());
                                 }),
                         c_daba});
      results.push_back({"forward_dynamics_derivatives", "pinocchio_codegen_raw",
                         "generated partial_aba_forward_zero (" + std::to_string(3 * n * n) + " entries)",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_daba.call_raw(s.x_aba.data());
                                   escape(cg_daba.out.data());
                                 }),
                         c_daba});
      results.push_back({"gravity_derivative", "pinocchio_codegen",
                         "CodeGenGravityDerivatives::evalFunction(q) (ours)",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_dg.evalFunction(s.q);
                                   escape(cg_dg.y().data());
                                 }),
                         c_dg});
      results.push_back({"gravity_derivative", "pinocchio_codegen_raw", "generated partial_gravity_forward_zero",
                         time_fn(cfg, states,
                                 [&](const State & s) {
                                   cg_dg.call_raw(s.q.data());
                                   escape(cg_dg.out.data());
                                 }),
                         c_dg});
    }
    catch (const std::exception & e)
    {
      codegen_note = std::string("code generation failed: ") + e.what();
      std::cout << codegen_note << "\n\n";
    }
  }
  else
    codegen_note = "code generation skipped (--no-codegen)";
#endif

  // ---- report
  std::cout << "| function (dyngen name) | implementation | Pinocchio call | ns/call (median) | min | max rel. diff to dyngen |\n"
            << "| --- | --- | --- | ---: | ---: | ---: |\n";
  char buf[512];
  for (const Result & r : results)
  {
    std::snprintf(buf, sizeof buf, "| `%s` | %s | %s | %.1f | %.1f | %.1e |\n", r.function.c_str(),
                  r.implementation.c_str(), r.what.c_str(), r.t.median_ns, r.t.min_ns, r.err);
    std::cout << buf;
  }
  if (!codegen_note.empty())
    std::cout << "\nNote: " << codegen_note << "\n";

  if (!csv_out.empty())
  {
    std::ofstream out(csv_out);
    out << "robot,function,implementation,median_ns,min_ns,what\n";
    for (const Result & r : results)
    {
      std::snprintf(buf, sizeof buf, "%s,%s,%s,%.3f,%.3f,\"%s\"\n", robot_csv.c_str(), r.function.c_str(),
                    r.implementation.c_str(), r.t.median_ns, r.t.min_ns, r.what.c_str());
      out << buf;
    }
    std::cerr << "wrote " << csv_out << "\n";
  }
  return 0;
}
