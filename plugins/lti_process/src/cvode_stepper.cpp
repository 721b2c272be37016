// The only translation unit that includes SUNDIALS. SUNDIALS is linked statically into this plugin
// with its symbols kept local (-Wl,--exclude-libs,ALL), because libSimTKmath exports its own old
// N_Vector functions and would otherwise capture our calls (docs/architecture.md, "SUNDIALS next to
// Simbody").
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <stdexcept>
#include <string>

#include "zoh_stepper.hpp"

namespace simtune::lti_process {
namespace {

class CvodeStepper final : public ZohStepper {
 public:
  CvodeStepper(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, CvodeMethod method, double rtol,
               double atol)
      : a_(a), b_(b), bw_(Eigen::VectorXd::Zero(a.rows())), w_(Eigen::VectorXd::Zero(b.cols())) {
    const auto n = static_cast<sunindextype>(a.rows());
    check(SUNContext_Create(nullptr, &context_), "SUNContext_Create");
    y_ = N_VNew_Serial(n, context_);
    if (!y_) throw std::runtime_error("CVODE: N_VNew_Serial failed");
    N_VConst(0.0, y_);
    memory_ = CVodeCreate(method == CvodeMethod::kBdf ? CV_BDF : CV_ADAMS, context_);
    if (!memory_) throw std::runtime_error("CVODE: CVodeCreate failed");
    check(CVodeInit(memory_, &CvodeStepper::rhs, 0.0, y_), "CVodeInit");
    check(CVodeSetErrHandlerFn(memory_, &CvodeStepper::on_error, this), "CVodeSetErrHandlerFn");
    check(CVodeSetUserData(memory_, this), "CVodeSetUserData");
    check(CVodeSStolerances(memory_, rtol, atol), "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(memory_, 200000), "CVodeSetMaxNumSteps");
    if (method == CvodeMethod::kBdf) {
      matrix_ = SUNDenseMatrix(n, n, context_);
      solver_ = SUNLinSol_Dense(y_, matrix_, context_);
      if (!matrix_ || !solver_) throw std::runtime_error("CVODE: dense linear solver failed");
      check(CVodeSetLinearSolver(memory_, solver_, matrix_), "CVodeSetLinearSolver");
      check(CVodeSetJacFn(memory_, &CvodeStepper::jacobian), "CVodeSetJacFn");
    } else {
      nonlinear_ = SUNNonlinSol_FixedPoint(y_, 0, context_);
      if (!nonlinear_) throw std::runtime_error("CVODE: fixed-point solver failed");
      check(CVodeSetNonlinearSolver(memory_, nonlinear_), "CVodeSetNonlinearSolver");
    }
  }

  ~CvodeStepper() override {
    if (memory_) CVodeFree(&memory_);
    if (nonlinear_) SUNNonlinSolFree(nonlinear_);
    if (solver_) SUNLinSolFree(solver_);
    if (matrix_) SUNMatDestroy(matrix_);
    if (y_) N_VDestroy(y_);
    if (context_) SUNContext_Free(&context_);
  }
  CvodeStepper(const CvodeStepper&) = delete;
  CvodeStepper& operator=(const CvodeStepper&) = delete;

  bool advance(Eigen::VectorXd& x, const Eigen::VectorXd& w, double t, double h) override {
    // The held input jumps at every tick, so the multistep history is restarted there.
    w_ = w;
    bw_.noalias() = b_ * w_;
    double* y = N_VGetArrayPointer(y_);
    for (Eigen::Index i = 0; i < x.size(); ++i) y[i] = x[i];
    if (CVodeReInit(memory_, t, y_) != CV_SUCCESS) return fail("CVodeReInit failed");
    if (CVodeSetStopTime(memory_, t + h) != CV_SUCCESS) return fail("CVodeSetStopTime failed");
    double reached = t;
    const int flag = CVode(memory_, t + h, y_, &reached, CV_NORMAL);
    long steps = 0, evaluations = 0;
    CVodeGetNumSteps(memory_, &steps);
    CVodeGetNumRhsEvals(memory_, &evaluations);
    steps_ += steps;
    evaluations_ += evaluations;
    if (flag < 0) return fail(failure_text_[0] ? failure_text_ : "CVODE failed");
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = y[i];
    return true;
  }
  [[nodiscard]] const char* failure() const override { return failure_; }
  [[nodiscard]] std::int64_t internal_steps() const override { return steps_; }
  [[nodiscard]] std::int64_t rhs_evaluations() const override { return evaluations_; }

 private:
  static void check(int flag, const char* what) {
    if (flag != 0) throw std::runtime_error(std::string("CVODE: ") + what + " failed");
  }
  bool fail(const char* why) {
    failure_ = why;
    return false;
  }
  static int rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<CvodeStepper*>(data);
    const auto n = self->a_.rows();
    Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), n);
    Eigen::Map<Eigen::VectorXd> dx(N_VGetArrayPointer(ydot), n);
    dx.noalias() = self->a_ * x;
    dx += self->bw_;
    return 0;
  }
  static int jacobian(sunrealtype /*t*/, N_Vector /*y*/, N_Vector /*fy*/, SUNMatrix jac, void* data,
                      N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<CvodeStepper*>(data);
    const auto n = self->a_.rows();
    for (Eigen::Index j = 0; j < n; ++j) {
      sunrealtype* column = SUNDenseMatrix_Column(jac, static_cast<sunindextype>(j));
      for (Eigen::Index i = 0; i < n; ++i) column[i] = self->a_(i, j);
    }
    return 0;
  }
  static void on_error(int /*code*/, const char* /*module*/, const char* /*function*/,
                       char* message, void* data) {
    // No I/O in the loop: keep the first part of the message for the step status.
    auto* self = static_cast<CvodeStepper*>(data);
    std::size_t i = 0;
    for (; message && message[i] && i + 1 < sizeof(self->failure_text_); ++i)
      self->failure_text_[i] = message[i];
    self->failure_text_[i] = '\0';
  }

  Eigen::MatrixXd a_, b_;
  Eigen::VectorXd bw_, w_;
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  void* memory_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  SUNNonlinearSolver nonlinear_ = nullptr;
  const char* failure_ = "";
  char failure_text_[160] = {};
  std::int64_t steps_ = 0, evaluations_ = 0;
};

}  // namespace

std::unique_ptr<ZohStepper> make_cvode_stepper(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                               CvodeMethod method, double rtol, double atol) {
  return std::make_unique<CvodeStepper>(a, b, method, rtol, atol);
}

}  // namespace simtune::lti_process
