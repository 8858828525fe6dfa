#include <gtest/gtest.h>

#include <cmath>

#include "sabci/eeg/montage.hpp"
#include "sabci/rig/rig.hpp"

using namespace sabci::eeg;

TEST(Montage, NormalisesLabels) {
  EXPECT_EQ(montage::normalise("Fc5."), "FC5");
  EXPECT_EQ(montage::normalise("FP1"), "Fp1");
  EXPECT_EQ(montage::normalise("cz"), "Cz");
  EXPECT_EQ(montage::normalise("Cz.."), "Cz");
  EXPECT_EQ(montage::normalise("EEG C3-REF"), "C3");
  EXPECT_EQ(montage::normalise("Af7."), "AF7");
  EXPECT_EQ(montage::normalise("T3"), "T3");
  EXPECT_EQ(montage::normalise(" Channel 1  "), "Channel 1");
  EXPECT_TRUE(montage::sameSite("T3", "T7"));
  EXPECT_TRUE(montage::sameSite("t6", "P8"));
  EXPECT_FALSE(montage::sameSite("C3", "C4"));
}

TEST(Montage, PositionsFollowThe1010System) {
  EXPECT_NEAR(montage::angleDeg("Cz", "C3"), 36.0, 1e-9);   // 20 % of the 180° arc
  EXPECT_NEAR(montage::angleDeg("Cz", "T7"), 72.0, 1e-9);
  EXPECT_NEAR(montage::angleDeg("Cz", "Pz"), 36.0, 1e-9);
  EXPECT_NEAR(montage::angleDeg("C3", "C4"), 72.0, 1e-9);
  // Fp1 and Fp2 are two 18° steps apart on the ring 72° from the vertex (spherical law of cosines)
  const double r = 72.0 * M_PI / 180, d = 36.0 * M_PI / 180;
  EXPECT_NEAR(montage::angleDeg("Fp1", "Fp2"), std::acos(std::cos(r) * std::cos(r) + std::sin(r) * std::sin(r) * std::cos(d)) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(montage::angleDeg("C3", "C1"), 18.0, 1e-9);
  EXPECT_NEAR(montage::angleDeg("F3", "F4"), montage::angleDeg("P3", "P4"), 1e-9);  // symmetric front/back
  EXPECT_FALSE(montage::position("Channel 1").has_value());
}

TEST(Montage, LaplacianNeighbours) {
  const auto& paper = sabci::rig::paperMontage();
  std::vector<std::string> labels;
  for (const auto& l : paper) labels.push_back(montage::normalise(l));
  auto names = [&](const std::vector<std::size_t>& idx) {
    std::vector<std::string> n;
    for (auto i : idx) n.push_back(labels[i]);
    std::sort(n.begin(), n.end());
    return n;
  };
  const std::size_t c3 = 4;
  ASSERT_EQ(labels[c3], "C3");
  // the paper's 19-channel cap: the large Laplacian of C3 is F3, T3, P3, Cz (McFarland et al. 1997)
  EXPECT_EQ(names(montage::neighbours(labels, c3, montage::Laplacian::kLarge)),
            (std::vector<std::string>{"Cz", "F3", "P3", "T3"}));
  EXPECT_TRUE(montage::neighbours(labels, c3, montage::Laplacian::kSmall).empty());
  const std::vector<std::string> dense{"C3", "FC3", "C5", "C1", "CP3", "Cz", "F3", "P3", "T7"};
  std::vector<std::string> got;
  for (auto i : montage::neighbours(dense, 0, montage::Laplacian::kSmall)) got.push_back(dense[i]);
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, (std::vector<std::string>{"C1", "C5", "CP3", "FC3"}));
}
