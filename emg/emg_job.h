// One `cosim emg process` job: which recording, which channels, how to process them and
// where the envelopes go. Built from command-line flags (cli/cmd_emg.cc) or read from an
// EMG XML file:
//
//   <emg>
//     <input file="trial.c3d"/>
//     <mvc file="mvc.c3d"/>                       (any number)
//     <channel name="deltoid" type="surface" sources="DELT1,DELT2,DELT3"/>
//     <channel name="supraspinatus" type="indwelling" sources="SUPSP"/>
//     <options normalise="mvc" nyquist="error" band_low="20" band_high="500"
//              envelope="4" mvc_window="0.5" out_rate="100"/>
//     <output sto="envelopes.sto" svg="envelopes.svg"/>
//   </emg>
//
// Relative paths are relative to the XML file. Errors: std::invalid_argument
// "<file>:<line>: <element>: <what>".
#pragma once

#include <string>
#include <vector>

#include "emg/pipeline.h"

namespace cosim::emg {

struct EmgJob {
  std::string input;
  std::vector<std::string> mvc_files;
  std::vector<ChannelSpec> channels;
  ProcessOptions options;
  bool normalise_given = false;  // else: mvc if MVC files are given, none otherwise
  double out_rate_hz = 0.0;      // > 0: resample the envelopes [Hz]
  std::string out_sto = "envelopes.sto";
  std::string out_svg;           // empty: no plot
};

// Reads an EMG XML job file (above).
EmgJob ReadEmgJob(const std::string& path);
// Same from text; `source` names it in errors, `base_dir` resolves relative paths.
EmgJob ParseEmgJob(const std::string& xml, const std::string& source, const std::string& base_dir);

// "mvc", "trial-peak" (or "peak"), "none"; else std::invalid_argument.
Normalisation ParseNormalisation(const std::string& s);
// "error", "highpass" (or "high-pass"); else std::invalid_argument.
NyquistPolicy ParseNyquist(const std::string& s);
// The whole of `s` as a finite number; else std::invalid_argument "<what>: '<s>' is not a number".
double ParseJobNumber(const std::string& s, const std::string& what);
// Non-empty items of a `sep`-separated list ("A,B,,C" -> A B C).
std::vector<std::string> SplitList(const std::string& s, char sep = ',');

}  // namespace cosim::emg
