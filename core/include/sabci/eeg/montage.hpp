#pragma once
// 10-20 / 10-10 electrode names, positions and neighbour sets (for the Laplacians of the
// decoding chapter, paper section 3.3).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace sabci::eeg::montage {

// "Fc5." -> "FC5", "FP1" -> "Fp1", "cz" -> "Cz", "EEG C3-REF" -> "C3"; labels that are not
// electrode sites are returned trimmed but otherwise unchanged ("Channel 1", "#001").
std::string normalise(const std::string& label);
// The 10-10 name of a site whose old 10-20 name differs: T3 -> T7, T4 -> T8, T5 -> P7, T6 -> P8.
std::string modernName(const std::string& label);
// Same electrode site? (normalised, old and new names: T3 = T7).
bool sameSite(const std::string& a, const std::string& b);
// Unit vector on the head sphere (x right, y nose, z vertex), if the site is known.
std::optional<Eigen::Vector3d> position(const std::string& label);
double angleDeg(const std::string& a, const std::string& b);  // great-circle angle, NaN if unknown

enum class Laplacian { kSmall, kLarge };
// Neighbours of `channel` among `labels` for the small (nearest, ~10 % of the head arc) or large
// (next ring, ~20 %, e.g. C3: F3, T3, P3, Cz in the paper's 19-channel cap) Laplacian: up to
// four, nearest first. Empty if the montage has none at that distance.
std::vector<std::size_t> neighbours(const std::vector<std::string>& labels, std::size_t channel, Laplacian kind);

// What a channel records, from its label (BIDS channels.tsv types): EOG (HEOG, VEOG, "EOG:ch01",
// "EOG L"), EMG, ECG ("ECG", "EKG"), MISC (triggers and status channels), else EEG (a 10-10 site,
// or a label that says nothing else, as "Channel 1": the recording is an EEG's). Only EEG channels
// are ever a decoder's features when the artefact gate is on (decode/artefact_gate.hpp).
enum class ChannelKind { kEeg, kEog, kEmg, kEcg, kMisc };
ChannelKind kindOf(const std::string& label);
const char* kindName(ChannelKind k);  // "EEG", "EOG", "EMG", "ECG", "MISC"

// Every 10-10 site sabci knows, in a canonical order.
const std::vector<std::string>& knownSites();

}  // namespace sabci::eeg::montage
