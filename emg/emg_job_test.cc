#include "emg/emg_job.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace cosim::emg {
namespace {

std::string ErrorOf(const std::string& xml) {
  try {
    ParseEmgJob(xml, "job.xml", "/data");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(EmgJobTest, ReadsAJobWithPathsRelativeToTheFile) {
  const EmgJob j = ParseEmgJob(R"(<emg>
  <input file="trial.c3d"/>
  <mvc file="/abs/mvc.c3d"/>
  <channel name="deltoid" type="surface" sources="DELT1,DELT2"/>
  <channel name="SUPSP" type="indwelling"/>
  <options normalise="trial-peak" nyquist="highpass" band_low="10" envelope="6" out_rate="100"/>
  <output sto="env.sto" svg="env.svg"/>
</emg>)",
                               "job.xml", "/data");
  EXPECT_EQ(j.input, "/data/trial.c3d");
  EXPECT_EQ(j.mvc_files, (std::vector<std::string>{"/abs/mvc.c3d"}));
  ASSERT_EQ(j.channels.size(), 2u);
  EXPECT_EQ(j.channels[0].sources, (std::vector<std::string>{"DELT1", "DELT2"}));
  EXPECT_EQ(j.channels[1].sources, (std::vector<std::string>{"SUPSP"}));
  EXPECT_EQ(j.channels[1].type, ChannelType::kIndwelling);
  EXPECT_EQ(j.options.normalisation, Normalisation::kTrialPeak);
  EXPECT_TRUE(j.normalise_given);
  EXPECT_EQ(j.options.nyquist, NyquistPolicy::kHighPassOnly);
  EXPECT_EQ(j.options.band_low_hz, 10.0);
  EXPECT_EQ(j.out_rate_hz, 100.0);
  EXPECT_EQ(j.out_sto, "/data/env.sto");
}

TEST(EmgJobTest, BadJobsNameTheFileLineAndElement) {
  EXPECT_NE(ErrorOf("<emg>\n<input file='a.c3d'/>\n<channel name='x'/>\n<options envelope='fast'/>\n</emg>")
                .find("job.xml:4: <options>: envelope: 'fast' is not a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf("<emg>\n<input/>\n</emg>").find("job.xml:2: <input>: missing attribute 'file'"), std::string::npos);
  EXPECT_NE(ErrorOf("<emg>\n<input file='a'/>\n<chanel name='x'/>\n</emg>").find("job.xml:3: <chanel>: unknown element"),
            std::string::npos);
  EXPECT_NE(ErrorOf("<emg><input file='a'/></emg>").find("job.xml: no <channel"), std::string::npos);
  EXPECT_NE(ErrorOf("<emg><channel name='x' type='needle'/><input file='a'/></emg>").find("needle"), std::string::npos);
  EXPECT_NE(ErrorOf("<emg").find("job.xml:1:"), std::string::npos);
  EXPECT_NE(ErrorOf("<other/>").find("root element must be <emg>"), std::string::npos);
  EXPECT_THROW(ReadEmgJob("/nonexistent/job.xml"), std::invalid_argument);
}

}  // namespace
}  // namespace cosim::emg
