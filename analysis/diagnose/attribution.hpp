// flowlayer diagnose — naming the cause: each candidate cause's sensitivity runs give the
// simulated observables at a few values of its parameter; between them each observable's change
// from the base model is interpolated linearly in the parameter. The parameter value that best
// turns the base model's residuals into the measured data (least squares in units of the combined
// CI) gives each cause its score: the fraction of the residuals' chi² it removes. Causes are
// ranked by score, each with what it explains (flagged residuals it brings inside the combined
// CI), what it leaves and what it breaks. Definitions: doc/diagnose.md.
#pragma once

#include "analysis/diagnose/residuals.hpp"

#include <map>
#include <string>
#include <vector>

namespace fl::diagnose {

/// The simulated estimates of one cause at each sampled value of its parameter, the base
/// model's value among them.
struct CauseResponse {
  std::string cause;      ///< registry name, e.g. "wall-friction"
  std::string parameter;  ///< the setup key it changes
  double base_value = 0.0;
  bool discrete = false;       ///< only the sampled values are candidates (no value between them)
  std::vector<double> values;  ///< sampled values, base_value included
  std::vector<Estimates> at;   ///< estimates at each value (same order)
};

/// The predicted change of one observable at parameter value p: linear interpolation of
/// (mean at value − mean at the base value) between the sampled values; nullopt outside them or
/// when a sampled value lacks the observable.
[[nodiscard]] std::optional<double> predicted_change(const CauseResponse& r, const std::string& name, double p);

struct Attribution {
  std::string cause, parameter;
  double base_value = 0.0;
  double estimate = 0.0;      ///< parameter value minimising chi² over every residual
  double fit_estimate = 0.0;  ///< parameter value minimising chi² over the fit set only
  double score = 0.0;         ///< 1 − chi²(estimate) / chi²(base) over every residual
  double chi2_before = 0.0, chi2_predicted = 0.0;
  std::map<std::string, double> predicted_z;  ///< z after the change predicted at `estimate`
  std::vector<std::string> explains;          ///< flagged before, inside the combined CI after
  std::vector<std::string> leaves;            ///< flagged before and after
  std::vector<std::string> breaks;            ///< inside before, flagged after
};

/// Every cause's attribution, best score first (ties: registry order). `fit` names the
/// observables the fit estimate uses (empty: all). The parameter is searched on 401 equally
/// spaced values over the sampled range (a discrete cause: on its sampled values). Throws std::invalid_argument for a
/// response whose values and estimates differ in count or that lacks its base value.
[[nodiscard]] std::vector<Attribution> attribute(const std::vector<Residual>& base,
                                                 const std::vector<CauseResponse>& responses,
                                                 const std::vector<std::string>& fit = {});

/// The causes of a ranking (attribute's order) that the residuals do not tell apart from the top
/// one: each removes some chi² and leaves a chi² within `dchi2` of the top cause's (1: one
/// standard deviation of a fitted parameter). More than one name: the observables cannot name a
/// cause — one KPI, for instance, is matched by any cause whose range reaches it.
[[nodiscard]] std::vector<std::string> indistinguishable(const std::vector<Attribution>& ranking, double dchi2 = 1.0);

}  // namespace fl::diagnose
