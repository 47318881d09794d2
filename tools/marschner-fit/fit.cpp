#include "fit.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "table.h"

namespace marschner_fit {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The largest |S / sigma| a sample may have: the cost sums 3 N squares of
// residuals, which must stay finite (1e150^2 = 1e300, far below DBL_MAX / 3N).
// 1.3 took S = 1.797e308 and failed with a NaN cost.
constexpr double kLargestScaledValue = 1e150;

std::string sample_place(const std::string &path, size_t k, const marschner_tables::Sample &s)
{
    std::ostringstream o;
    o << path << ": sample " << k + 1 << " (theta_i " << s.theta_i << ", phi_i " << s.phi_i
      << ", theta_r " << s.theta_r << ", phi_r " << s.phi_r << ")";
    return o.str();
}

double radians(double deg)
{
    // The table's +-90 deg is the library's +-fl(pi/2) exactly.
    return std::clamp(deg * (kPi / 180.0), -kPi / 2, kPi / 2);
}

} // namespace

Data load_tables(const std::vector<std::string> &paths, Weights weights, double sigma_floor)
{
    if (paths.empty()) throw UsageError("no table given");
    std::vector<marschner_tables::Table> tables;
    for (const std::string &path : paths) {
        tables.push_back(marschner_tables::read_table(path));
        const std::string *quantity = tables.back().find("quantity");
        if (quantity && *quantity != "S")
            throw FitError(path + ": quantity is '" + *quantity +
                             "'; the fit needs S (1/sr) over all four angles");
    }
    bool use_sigma = false;
    size_t with_sigma = 0;
    for (const auto &t : tables) with_sigma += t.has_sigma;
    if (weights != Weights::none) {
        size_t with = 0;
        for (const auto &t : tables) with += t.has_sigma;
        if (weights == Weights::sigma && with < tables.size())
            for (size_t j = 0; j < tables.size(); ++j)
                if (!tables[j].has_sigma)
                    throw FitError(paths[j] + ": --weights sigma, but the table has no sigma columns");
        if (with > 0 && with < tables.size())
            for (size_t j = 0; j < tables.size(); ++j)
                if (!tables[j].has_sigma)
                    throw FitError(paths[j] + ": has no sigma columns while " + paths[0] +
                                     " and others do; weights must be all or none (--weights none)");
        use_sigma = with == tables.size();
    }
    Data d;
    d.weighted = use_sigma;
    for (size_t j = 0; j < tables.size(); ++j) {
        const auto &t = tables[j];
        double floor[3];
        for (int c = 0; c < 3; ++c) {
            std::vector<double> positive;
            for (const auto &s : t.samples)
                if (s.sigma[c] > 0) positive.push_back(s.sigma[c]);
            std::nth_element(positive.begin(), positive.begin() + positive.size() / 2, positive.end());
            floor[c] = positive.empty() ? std::numeric_limits<double>::infinity()
                                        : sigma_floor * positive[positive.size() / 2];
            if (use_sigma && !std::isfinite(floor[c]))
                throw FitError(paths[j] + ": every sigma of channel " + "RGB"[c] +
                                 " is 0; nothing to weigh by (--weights none)");
        }
        for (size_t k = 0; k < t.samples.size(); ++k) {
            const auto &s = t.samples[k];
            for (int c = 0; c < 3; ++c)
                if (!(s.value[c] >= 0.0))
                    throw FitError(sample_place(paths[j], k, s) + ": negative " + "RGB"[c] +
                                     " value " + std::to_string(s.value[c]) + "; S is >= 0");
            for (int c = 0; c < 3; ++c) {
                double scale = use_sigma ? std::max(s.sigma[c], floor[c]) : 1.0;
                if (!(std::fabs(s.value[c]) / scale <= kLargestScaledValue)) {
                    char what[200];
                    std::snprintf(what, sizeof what,
                                  ": %c value %.6g%s is too large to fit: S / sigma must stay below "
                                  "%g, so that the squares of the residuals are finite",
                                  "RGB"[c], s.value[c],
                                  use_sigma ? (" over sigma " + std::to_string(scale)).c_str() : "",
                                  kLargestScaledValue);
                    throw FitError(sample_place(paths[j], k, s) + what);
                }
            }
            d.theta_i.push_back(radians(s.theta_i));
            d.phi_i.push_back(s.phi_i * (kPi / 180.0));
            d.theta_r.push_back(radians(s.theta_r));
            d.phi_r.push_back(s.phi_r * (kPi / 180.0));
            for (int c = 0; c < 3; ++c) {
                d.value.push_back(s.value[c]);
                d.sigma.push_back(use_sigma ? std::max(s.sigma[c], floor[c]) : 1.0);
                if (with_sigma == tables.size()) d.error.push_back(std::max(s.sigma[c], floor[c]));
            }
        }
    }
    // A channel whose sigmas are all 0 has no error to compare with.
    for (double e : d.error)
        if (!std::isfinite(e)) {
            d.error.clear();
            break;
        }
    return d;
}

std::vector<size_t> jackknife_groups(const Data &data, size_t &count, std::string &how)
{
    // Keys in degrees rounded to 1e-6, as the curves group incident directions.
    auto key = [](double rad) { return std::llround(rad * 180.0 / kPi * 1e6); };
    for (int rows = 0; rows < 2; ++rows) {
        std::map<std::array<long long, 3>, std::vector<size_t>> members;
        for (size_t i = 0; i < data.size(); ++i)
            members[{key(data.theta_i[i]), key(data.phi_i[i]), rows ? key(data.theta_r[i]) : 0}]
                .push_back(i);
        if (members.size() < kMinGroups) continue;
        // More than kMaxGroups: neighbours in (theta_i, phi_i) order share a group.
        count = std::min(members.size(), kMaxGroups);
        std::vector<size_t> group(data.size());
        size_t rank = 0;
        for (const auto &m : members) {
            for (size_t i : m.second) group[i] = rank * count / members.size();
            ++rank;
        }
        how = rows ? "(theta_i, phi_i, theta_r) rows" : "incident directions";
        if (count < members.size()) how += " in " + std::to_string(count) + " blocks";
        return group;
    }
    count = 0;
    how = "fewer than " + std::to_string(kMinGroups) + " rows of samples";
    return {};
}

namespace {

// The parameters whose gradient a block needs: the free ones and what is tied to them.
uint32_t wanted_mask(const ParameterSet &s)
{
    uint32_t mask = 0;
    for (int k = 0; k < kParamCount; ++k)
        if (s.state[k] == State::free ||
            (s.state[k] == State::tied && s.state[param_info(k).tied_to] == State::free))
            mask |= MARSCHNER_PARAM_BIT(k);
    return mask;
}

// The model over every sample at once, before Ceres evaluates the residual blocks:
// one model per evaluation point and one marschner_eval_gradient_batch call per
// thread's share of the samples. Holds each residual (S_model - S) / sigma and its
// row of the Jacobian over the fifteen parameters, the chain rule through the
// ties applied and the non-free columns 0.
class BatchEvaluation final : public ceres::EvaluationCallback {
public:
    BatchEvaluation(const Data &data, const ParameterSet &layout, int32_t azimuthal,
                    const double *x, int threads)
        : data_(data), layout_(layout), azimuthal_(azimuthal), x_(x),
          threads_(std::max(1, threads)), wanted_(wanted_mask(layout))
    {
    }

    void PrepareForEvaluation(bool jacobians, bool new_point) override
    {
        if (!new_point && (!jacobians || have_jacobian_)) return;
        ParameterSet s = layout_;
        for (int k = 0; k < kParamCount; ++k) s.value[k] = x_[k];
        s.apply_ties();
        marschner_params_t p = s.to_params(azimuthal_);
        marschner_model_t *model = nullptr;
        ok_ = marschner_model_create(&p, &model) == MARSCHNER_SUCCESS;
        have_jacobian_ = false;
        if (!ok_) return;
        size_t n = data_.size();
        residual_.resize(3 * n);
        grad_.resize(jacobians ? 3 * n * kParamCount : 0);
        std::vector<marschner_result_t> rc(static_cast<size_t>(threads_), MARSCHNER_SUCCESS);
        auto work = [&](int t) {
            size_t begin = n * static_cast<size_t>(t) / static_cast<size_t>(threads_);
            size_t end = n * static_cast<size_t>(t + 1) / static_cast<size_t>(threads_);
            if (end > begin)
                rc[static_cast<size_t>(t)] = marschner_eval_gradient_batch(
                    model, end - begin, &data_.theta_i[begin], &data_.phi_i[begin],
                    &data_.theta_r[begin], &data_.phi_r[begin], jacobians ? wanted_ : 0,
                    &residual_[3 * begin], jacobians ? &grad_[3 * begin * kParamCount] : nullptr);
            for (size_t r = 3 * begin; r < 3 * end; ++r) finish_row(s, r, jacobians);
        };
        std::vector<std::thread> pool;
        for (int t = 1; t < threads_; ++t) pool.emplace_back(work, t);
        work(0);
        for (auto &t : pool) t.join();
        marschner_model_destroy(model);
        for (marschner_result_t r : rc) ok_ = ok_ && r == MARSCHNER_SUCCESS;
        for (double r : residual_) ok_ = ok_ && std::isfinite(r);
        have_jacobian_ = ok_ && jacobians;
    }

    bool ok() const { return ok_; }
    const double *residual(size_t i) const { return &residual_[3 * i]; }
    const double *jacobian(size_t i) const { return &grad_[3 * i * kParamCount]; }

private:
    // S into a weighted residual, and the gradient row into its Jacobian row.
    void finish_row(const ParameterSet &s, size_t r, bool jacobians)
    {
        double inv = 1.0 / data_.sigma[r];
        residual_[r] = (residual_[r] - data_.value[r]) * inv;
        if (!jacobians) return;
        double *g = &grad_[r * kParamCount];
        double row[kParamCount];
        for (int k = 0; k < kParamCount; ++k) {
            row[k] = 0.0;
            if (s.state[k] != State::free) continue;
            double d = g[k];
            for (int t = 0; t < kParamCount; ++t)
                if (s.state[t] == State::tied && param_info(t).tied_to == k)
                    d += param_info(t).tie_factor * g[t];
            row[k] = d * inv;
        }
        std::copy(row, row + kParamCount, g);
    }

    const Data &data_;
    ParameterSet layout_;
    int32_t azimuthal_;
    const double *x_;
    int threads_;
    uint32_t wanted_;
    bool ok_ = false, have_jacobian_ = false;
    std::vector<double> residual_, grad_;
};

// The one sigma beyond which parameter k's value is undetermined (fit.h).
double undetermined_limit(const ParameterSet &s, int k, int32_t azimuthal)
{
    double width = param_info(k).upper - lower_bound(k, azimuthal);
    return std::max(std::fabs(s.value[k]), kUndeterminedRange * width);
}

// Which free parameters the data determine, from the Gauss-Newton normal matrix
// A = J^T J of the weighted residuals at the fit (the robust loss left out; it
// only reweighs samples): a zero column (S does not depend on the parameter,
// e.g. a sigma_a so large that TT and TRT are gone) or a null direction of A
// scaled to a unit diagonal (eigenvalue below 1e-12 of the largest, the rounding
// of the sums) through the parameter makes its one sigma infinite; otherwise it
// is sqrt(residual variance * (A^-1)_kk). Sets jacobian_stddev and the
// undetermined flags this sigma implies (kUndeterminedRange).
void determination(const Data &data, const FitOptions &o, FitResult &result)
{
    result.jacobian_stddev.fill(std::numeric_limits<double>::quiet_NaN());
    const std::vector<int> &fr = result.free;
    size_t n = fr.size();
    double x[kParamCount];
    for (int k = 0; k < kParamCount; ++k) x[k] = result.params.value[k];
    BatchEvaluation batch(data, result.params, o.azimuthal, x, o.threads);
    batch.PrepareForEvaluation(true, true);
    if (!batch.ok()) return;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<long>(n), static_cast<long>(n));
    for (size_t i = 0; i < data.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double *g = batch.jacobian(i) + c * kParamCount;
            for (size_t p = 0; p < n; ++p)
                for (size_t q = 0; q <= p; ++q) a(static_cast<long>(p), static_cast<long>(q)) += g[fr[p]] * g[fr[q]];
        }
    a = a.selfadjointView<Eigen::Lower>();
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<long> kept;
    for (size_t p = 0; p < n; ++p) {
        double d = a(static_cast<long>(p), static_cast<long>(p));
        if (d > 0 && std::isfinite(d)) kept.push_back(static_cast<long>(p));
        else result.jacobian_stddev[fr[p]] = inf;
    }
    long m = static_cast<long>(kept.size());
    if (m > 0) {
        Eigen::VectorXd scale(m);
        for (long p = 0; p < m; ++p) scale(p) = std::sqrt(a(kept[p], kept[p]));
        Eigen::MatrixXd s(m, m);
        for (long p = 0; p < m; ++p)
            for (long q = 0; q < m; ++q) s(p, q) = a(kept[p], kept[q]) / (scale(p) * scale(q));
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(s);
        const Eigen::VectorXd &lambda = eig.eigenvalues();
        const Eigen::MatrixXd &v = eig.eigenvectors();
        double largest = lambda.maxCoeff();
        for (long p = 0; p < m; ++p) {
            double var = 0;
            for (long e = 0; e < m; ++e) {
                double weight = v(p, e) * v(p, e);
                // An eigenvector's entries carry rounding of about 1e-8 (eps over the gap).
                if (lambda(e) <= 1e-12 * largest) var += weight > 1e-6 ? inf : 0.0;
                else var += weight / lambda(e);
            }
            result.jacobian_stddev[fr[kept[p]]] =
                std::isinf(var) ? inf : std::sqrt(result.residual_variance * var) / scale(p);
        }
    }
    for (int k : fr)
        if (!(result.jacobian_stddev[k] <= undetermined_limit(result.params, k, o.azimuthal)))
            result.undetermined[k] = true;
}

// One sample's three channel residuals, read from the batch evaluation; a
// block per sample so that the robust loss weighs each sample on its own.
class SampleCost final : public ceres::SizedCostFunction<3, kParamCount> {
public:
    SampleCost(const BatchEvaluation &batch, size_t i) : batch_(batch), i_(i) {}

    bool Evaluate(double const *const *, double *residuals, double **jacobians) const override
    {
        if (!batch_.ok()) return false;
        std::copy(batch_.residual(i_), batch_.residual(i_) + 3, residuals);
        if (jacobians && jacobians[0])
            std::copy(batch_.jacobian(i_), batch_.jacobian(i_) + 3 * kParamCount, jacobians[0]);
        return true;
    }

private:
    const BatchEvaluation &batch_;
    size_t i_;
};

std::unique_ptr<ceres::LossFunction> make_loss(const FitOptions &o)
{
    if (o.loss == "huber") return std::make_unique<ceres::HuberLoss>(o.loss_scale);
    if (o.loss == "cauchy") return std::make_unique<ceres::CauchyLoss>(o.loss_scale);
    if (o.loss == "none") return nullptr;
    throw UsageError("--loss is huber, cauchy or none, got '" + o.loss + "'");
}

// One problem over a parameter vector x: a residual block per chunk, the
// non-free entries held by a SubsetManifold, bounds on the free ones.
struct Built {
    std::unique_ptr<ceres::LossFunction> loss;
    std::unique_ptr<BatchEvaluation> batch;
    std::unique_ptr<ceres::Problem> problem;
};

Built build(const Data &data, const ParameterSet &start, const FitOptions &o, double *x)
{
    Built b;
    b.loss = make_loss(o);
    b.batch = std::make_unique<BatchEvaluation>(data, start, o.azimuthal, x, o.threads);
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.evaluation_callback = b.batch.get();
    b.problem = std::make_unique<ceres::Problem>(po);
    for (int k = 0; k < kParamCount; ++k) x[k] = start.value[k];
    std::vector<int> constant;
    for (int k = 0; k < kParamCount; ++k)
        if (start.state[k] != State::free) constant.push_back(k);
    b.problem->AddParameterBlock(x, kParamCount,
                                 constant.empty() ? nullptr
                                                  : new ceres::SubsetManifold(kParamCount, constant));
    for (size_t i = 0; i < data.size(); ++i)
        b.problem->AddResidualBlock(new SampleCost(*b.batch, i), b.loss.get(), x);
    for (int k = 0; k < kParamCount; ++k) {
        if (start.state[k] != State::free) continue;
        b.problem->SetParameterLowerBound(x, k, lower_bound(k, o.azimuthal));
        b.problem->SetParameterUpperBound(x, k, param_info(k).upper);
    }
    return b;
}

// One Ceres solve from start.
StartResult solve(const Data &data, const ParameterSet &start, const FitOptions &o)
{
    StartResult sr;
    sr.start = start;
    double x[kParamCount];
    Built b = build(data, start, o, x);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o.max_iterations;
    so.num_threads = o.threads; // Ceres' own linear algebra; the model has its threads
    so.function_tolerance = 1e-10;
    so.parameter_tolerance = 1e-10;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, b.problem.get(), &summary);
    sr.end = start;
    for (int k = 0; k < kParamCount; ++k) sr.end.value[k] = x[k];
    sr.end.apply_ties();
    sr.initial_cost = summary.initial_cost;
    sr.final_cost = summary.final_cost;
    sr.iterations = static_cast<int>(summary.iterations.size()) - 1;
    sr.usable = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
    sr.termination = ceres::TerminationTypeToString(summary.termination_type);
    if (!sr.usable && !summary.message.empty()) sr.termination += ": " + summary.message;
    return sr;
}

// The samples of every group but `left_out`.
Data without_group(const Data &d, const std::vector<size_t> &group, size_t left_out)
{
    Data out;
    out.weighted = d.weighted;
    for (size_t i = 0; i < d.size(); ++i) {
        if (group[i] == left_out) continue;
        out.theta_i.push_back(d.theta_i[i]);
        out.phi_i.push_back(d.phi_i[i]);
        out.theta_r.push_back(d.theta_r[i]);
        out.phi_r.push_back(d.phi_r[i]);
        for (int c = 0; c < 3; ++c) {
            out.value.push_back(d.value[3 * i + c]);
            out.sigma.push_back(d.sigma[3 * i + c]);
        }
    }
    return out;
}

// Delete-one jackknife (Efron, "The Jackknife, the Bootstrap and Other
// Resampling Plans", eq. 3.2): var = (G - 1)/G sum_g (x_(g) - x_mean)^2 over
// the fits without group g, each started at the full fit. Leaving out a whole
// incident direction moves the fit by as much as the model's misfit depends on
// which directions it sees, which Ceres' covariance of independent residuals
// does not contain.
void jackknife(const Data &data, const FitOptions &o, FitResult &result)
{
    result.jackknife_stddev.fill(std::numeric_limits<double>::quiet_NaN());
    size_t count = 0;
    std::vector<size_t> group = jackknife_groups(data, count, result.jackknife_note);
    if (count == 0) return;
    std::vector<std::array<double, kParamCount>> values;
    for (size_t g = 0; g < count; ++g) {
        Data part = without_group(data, group, g);
        if (3 * part.size() <= result.free.size()) return;
        StartResult sr = solve(part, result.params, o);
        if (!sr.usable) {
            result.jackknife_note = "a fit without one group failed (" + sr.termination + ")";
            return;
        }
        values.push_back(sr.end.value);
    }
    double G = static_cast<double>(count);
    for (int k : result.free) {
        double mean = 0, sum = 0;
        for (const auto &v : values) mean += v[k] / G;
        for (const auto &v : values) sum += (v[k] - mean) * (v[k] - mean);
        result.jackknife_stddev[k] = std::sqrt((G - 1) / G * sum);
    }
    result.jackknife_groups = count;
}

// sum ((S_model - S) / error)^2 / dof at the fit, or NaN without errors.
double reduced_chi_square(const Data &data, const FitResult &result, int32_t azimuthal)
{
    if (data.error.size() != data.value.size()) return std::numeric_limits<double>::quiet_NaN();
    marschner_params_t p = result.params.to_params(azimuthal);
    marschner_model_t *model = nullptr;
    if (marschner_model_create(&p, &model) != MARSCHNER_SUCCESS)
        return std::numeric_limits<double>::quiet_NaN();
    std::vector<double> s(3 * data.size());
    marschner_result_t rc = marschner_eval_angles_batch(model, data.size(), data.theta_i.data(),
                                                        data.phi_i.data(), data.theta_r.data(),
                                                        data.phi_r.data(), s.data(), nullptr);
    marschner_model_destroy(model);
    if (rc != MARSCHNER_SUCCESS) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0;
    for (size_t r = 0; r < s.size(); ++r) {
        double z = (s[r] - data.value[r]) / data.error[r];
        sum += z * z;
    }
    return sum / static_cast<double>(result.residuals - result.free.size());
}

} // namespace

FitResult fit(const Data &data, const std::vector<ParameterSet> &starts, const FitOptions &o)
{
    auto t0 = std::chrono::steady_clock::now();
    FitResult result;
    result.free = starts.at(0).free_indices();
    if (result.free.empty()) throw UsageError("no parameter is free: nothing to fit");
    result.residuals = 3 * data.size();
    if (result.residuals <= result.free.size())
        throw FitError("the tables have " + std::to_string(result.residuals) +
                         " residuals for " + std::to_string(result.free.size()) +
                         " free parameters: too few to fit");

    double best_cost = std::numeric_limits<double>::infinity();
    for (const ParameterSet &start : starts) {
        StartResult sr = solve(data, start, o);
        if (sr.usable && sr.final_cost < best_cost) {
            best_cost = sr.final_cost;
            result.best = result.starts.size();
        }
        result.starts.push_back(sr);
    }
    if (!std::isfinite(best_cost))
        throw FitError("no start gave a usable fit (first: " + result.starts[0].termination +
                         "); check the start values and the data");
    result.params = result.starts[result.best].end;
    size_t dof = result.residuals - result.free.size();
    result.residual_variance = 2.0 * best_cost / static_cast<double>(dof);

    determination(data, o, result);
    // Ceres' covariance over the determined parameters, the others held: with
    // them free the Jacobian is rank deficient and Ceres gives no sigma at all.
    result.covariance_stddev.fill(std::numeric_limits<double>::quiet_NaN());
    ParameterSet held = result.params;
    for (int k : result.free)
        if (result.undetermined[k]) held.state[k] = State::fixed;
    result.covariance_free = held.free_indices();
    if (!o.covariance) {
        result.covariance_note = "not computed (--no-covariance)";
    } else if (result.covariance_free.empty()) {
        result.covariance_note = "not computed: no free parameter is determined by these data";
    } else {
        double x[kParamCount];
        Built b = build(data, held, o, x);
        ceres::Covariance::Options co;
        co.algorithm_type = ceres::DENSE_SVD;
        co.num_threads = o.threads;
        ceres::Covariance covariance(co);
        std::vector<std::pair<const double *, const double *>> blocks{{x, x}};
        const std::vector<int> &cf = result.covariance_free;
        size_t n = cf.size();
        std::vector<double> c(n * n);
        if (covariance.Compute(blocks, b.problem.get()) &&
            covariance.GetCovarianceBlockInTangentSpace(x, x, c.data())) {
            // Ceres takes the residuals as unit variance; scale by the estimate.
            result.covariance_ok = true;
            result.correlation.assign(n, std::vector<double>(n));
            for (size_t a = 0; a < n; ++a) {
                result.covariance_stddev[cf[a]] = std::sqrt(c[a * n + a] * result.residual_variance);
                for (size_t q = 0; q < n; ++q)
                    result.correlation[a][q] =
                        c[a * n + q] / std::sqrt(c[a * n + a] * c[q * n + q]);
            }
            if (n < result.free.size())
                result.covariance_note = "over the determined parameters only (the others held)";
        } else {
            result.covariance_note = "the Jacobian is rank deficient at the fit: some free "
                                     "parameters are not determined by these data";
        }
    }
    if (o.jackknife) {
        jackknife(data, o, result);
    } else {
        result.jackknife_stddev.fill(std::numeric_limits<double>::quiet_NaN());
        result.jackknife_note = "not computed (--no-jackknife)";
    }
    // A sigma from the covariance or the jackknife beyond the limit also leaves
    // the value undetermined.
    for (int k : result.free)
        for (double sigma : {result.covariance_stddev[k], result.jackknife_stddev[k]})
            if (std::isfinite(sigma) && sigma > undetermined_limit(result.params, k, o.azimuthal))
                result.undetermined[k] = true;
    result.reduced_chi_square = reduced_chi_square(data, result, o.azimuthal);
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
}

} // namespace marschner_fit
