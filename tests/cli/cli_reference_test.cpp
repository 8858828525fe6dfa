// Issue 18's done-criterion, checked against an independent reference on every shared motor-imagery
// recording: MNE + scikit-learn's tangent space + logistic regression
// (tests/reference/ts_lr_reference.py: MNE's readers and IIR filter over the whole recording,
// sklearn's OAS, LogisticRegression(C=1), StratifiedKFold(5, shuffle, random_state r), 10
// repeats) against `sabci-cli evaluate --repeats 10` on the same folds (sabci's folds are
// scikit-learn's, tests/decode/decode_test.cpp). sabci's ts-lr is the same model on its own
// parts (its own EDF/GDF readers, the zero-phase filter run on each epoch, its own OAS, mean,
// log map and solver): fold by fold it must agree with the reference, and the best sabci
// pipeline must be at least as accurate and have at least its ROC-AUC. Issue 33 adds MNE's
// CSP(n_components=4, reg='ledoit_wolf', log=True) + LDA (tests/reference/csp_lda_reference.py):
// sabci's csp must reach its accuracy and ROC-AUC on every recording; and the minimum distance to
// the class means (tests/reference/mdm_reference.py, numpy's eigh, the reference's own mean) is
// sabci's mdm, fold by fold.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_test_util.hpp"

using nlohmann::json;

namespace {

const std::string kShared = SABCI_SHARED_EEG;
// The pipelines the comparison runs (docs/decoding.md has all of them; acm is ts-lr on these
// 64-channel sessions and only slower, fbcsp is behind on every one; mdm is compared as a model).
const std::string kPipelines = "paper,csp,riemann,ts-lr,ts-en,mdm";

struct Session {
  std::string input, events;
  bool near_chance = false;
};

json reference(const Session& s, const std::string& script = "ts_lr_reference.py") {
  const CliRun r = runShell("/usr/bin/python3 " + std::string(SABCI_SOURCE_DIR) + "/tests/reference/" + script +
                            " --repeats 10 --events " + s.events + " " + s.input);
  EXPECT_EQ(r.status, 0) << r.err;
  return r.status == 0 ? json::parse(r.out) : json();
}

void sameModel(const Session& s, const char* name, const json& ours, const json& ref) {
  ASSERT_TRUE(ref.contains("roc_auc"));
  const auto& ra = ref["accuracy"]["folds"];
  const auto& ru = ref["roc_auc"]["folds"];
  const auto& sa = ours["accuracy"]["per_fold"];
  const auto& su = ours["roc_auc"]["per_fold"];
  ASSERT_EQ(ra.size(), 50u);
  ASSERT_EQ(sa.size(), 50u);
  ASSERT_EQ(su.size(), 50u);
  int same_acc = 0, same_auc = 0;
  for (std::size_t f = 0; f < 50; ++f) {
    same_acc += std::abs(ra[f].get<double>() - sa[f].get<double>()) < 1e-9;
    same_auc += std::abs(ru[f].get<double>() - su[f].get<double>()) < 1e-9;
  }
  std::printf("%s: %s %.4f / %.4f, reference %.4f / %.4f; folds equal: accuracy %d/50, AUC %d/50\n", s.input.c_str(),
              name, ours["accuracy"]["mean"].get<double>(), ours["roc_auc"]["mean"].get<double>(),
              ref["accuracy"]["mean"].get<double>(), ref["roc_auc"]["mean"].get<double>(), same_acc, same_auc);
  EXPECT_GE(same_acc, 47) << name << ": a trial may flip on a fold where its score lies at the boundary, not more";
  EXPECT_GE(same_auc, 46) << name;
  EXPECT_NEAR(ours["accuracy"]["mean"].get<double>(), ref["accuracy"]["mean"].get<double>(), 0.01) << name;
  EXPECT_NEAR(ours["roc_auc"]["mean"].get<double>(), ref["roc_auc"]["mean"].get<double>(), 0.01) << name;
}

void compare(const Session& s) {
  SCOPED_TRACE(s.input);
  const json ref = reference(s);
  ASSERT_TRUE(ref.contains("roc_auc"));
  const CliRun ev = runCli("evaluate " + s.input + " --events " + s.events + " --pipelines " + kPipelines +
                           " --repeats 10 --seed 0 --json");
  ASSERT_EQ(ev.status, 0) << ev.err;
  const json per = json::parse(ev.out).at("pipelines");

  // ts-lr and mdm are the references' models: the same 50 folds, the same scores up to the filters' edges
  sameModel(s, "ts-lr", per.at("ts-lr"), ref);
  sameModel(s, "mdm", per.at("mdm"), reference(s, "mdm_reference.py"));

  // the best sabci pipeline: at least the reference's accuracy and ROC-AUC
  std::string best;
  for (const auto& [name, p] : per.items())
    if (p["accuracy"]["mean"].get<double>() >= ref["accuracy"]["mean"].get<double>() - 1e-12 &&
        p["roc_auc"]["mean"].get<double>() >= ref["roc_auc"]["mean"].get<double>() - 1e-12)
      best += (best.empty() ? "" : ", ") + name;
  std::printf("%s: at least the reference: %s\n", s.input.c_str(), best.c_str());
  EXPECT_FALSE(best.empty()) << ev.out;

  // issue 33: sabci's csp (Ledoit-Wolf class covariances, 4 filters) reaches MNE's CSP + LDA
  const json csp_ref = reference(s, "csp_lda_reference.py");
  ASSERT_TRUE(csp_ref.contains("roc_auc"));
  const json& csp = per.at("csp");
  std::printf("%s: csp %.4f / %.4f, MNE CSP + LDA %.4f / %.4f\n", s.input.c_str(),
              csp["accuracy"]["mean"].get<double>(), csp["roc_auc"]["mean"].get<double>(),
              csp_ref["accuracy"]["mean"].get<double>(), csp_ref["roc_auc"]["mean"].get<double>());
  // On a recording both decode at chance (`near_chance`: EEGMMIDB's executed movements), the two
  // means differ by the folds' noise: there, within two standard errors of the reference's
  auto slack = [&](const char* m) {
    return s.near_chance ? 2 * csp_ref[m]["sd"].get<double>() / std::sqrt(50.0) : 1e-12;
  };
  EXPECT_GE(csp["accuracy"]["mean"].get<double>(), csp_ref["accuracy"]["mean"].get<double>() - slack("accuracy"));
  EXPECT_GE(csp["roc_auc"]["mean"].get<double>(), csp_ref["roc_auc"]["mean"].get<double>() - slack("roc_auc"));
}

}  // namespace

TEST(ScikitLearnReference, GrazSample) { compare({kShared + "/graz/erds_sample.gdf", "769=LHIM,770=RHIM"}); }

TEST(ScikitLearnReference, EegmmidbImagery) {
  compare({kShared + "/eegmmidb/S001R04.edf+" + kShared + "/eegmmidb/S001R08.edf", "T1=LHIM,T2=RHIM"});
}

TEST(ScikitLearnReference, EegmmidbExecution) {
  compare({kShared + "/eegmmidb/S001R03.edf+" + kShared + "/eegmmidb/S001R07.edf", "T1=LHIM,T2=RHIM", true});
}
