#include "core/matching/matching.hpp"

#include <cctype>

namespace core::matching {

namespace {
constexpr Detector kDetectors[] = {Detector::Orb, Detector::Akaze, Detector::Brisk, Detector::Sift,
                                   Detector::Kaze};
}

const char* to_string(Detector d) {
  switch (d) {
    case Detector::Orb: return "orb";
    case Detector::Akaze: return "akaze";
    case Detector::Brisk: return "brisk";
    case Detector::Sift: return "sift";
    case Detector::Kaze: return "kaze";
  }
  return "?";
}

Result<Detector, MatchError> parse_detector(const std::string& name) {
  // Case does not matter: people write ORB, SIFT and AKAZE as the papers do.
  std::string lower(name);
  for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
  for (Detector d : kDetectors)
    if (lower == to_string(d)) return d;
  if (lower == "surf")
    return fail(MatchError::Unsupported,
                "SURF is patented/non-free and not in this build; use sift or orb");
  return fail(MatchError::Unsupported,
              "unknown detector '" + name + "' (orb, akaze, brisk, sift or kaze)");
}

const char* to_string(GlobalStage g) {
  switch (g) {
    case GlobalStage::Auto: return "auto";
    case GlobalStage::Off: return "off";
    case GlobalStage::Always: return "always";
  }
  return "?";
}

Result<GlobalStage, MatchError> parse_global_stage(const std::string& name) {
  for (GlobalStage g : {GlobalStage::Auto, GlobalStage::Off, GlobalStage::Always})
    if (name == to_string(g)) return g;
  return fail(MatchError::Unsupported, "unknown global stage '" + name + "' (auto, off or always)");
}

}  // namespace core::matching
