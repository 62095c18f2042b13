// The recording's edge settings as the defaults of a parts run (parts/recording_params.hpp): a
// session that stores the follower's edge_max_rise is replayed with it, an explicit
// --set part_edge_max_rise wins, and a session without it (format 1/2) keeps the params' value.

#include <gtest/gtest.h>

#include "core/parts/part_params.hpp"
#include "core/parts/parts_engine.hpp"
#include "core/parts/parts_run_key.hpp"
#include "core/parts/recording_params.hpp"

namespace haptoscope::parts {
namespace {

session::SessionMetadata recorded_with(double rise) {
  session::SessionMetadata m;
  m.strategy = "edge-following";
  m.recording_params = {{"edge_max_rise", rise}};
  return m;
}

TEST(RecordingParamsForParts, TheRecordingsThresholdIsTheDefault) {
  const PartsParams p = with_recording_params(PartsParams{}, recorded_with(0.05));
  EXPECT_DOUBLE_EQ(p.regions.edge_max_rise, 0.05);
  EXPECT_EQ(edge_max_rise_source(PartsParams{}, recorded_with(0.05)), EdgeMaxRiseSource::recording);
  EXPECT_STREQ(to_string(EdgeMaxRiseSource::recording), "recording");
  // The stored run's key hashes the value used: the same key as giving 0.05 by hand.
  PartsParams by_hand;
  ASSERT_TRUE(set_parts_param(by_hand, "part_edge_max_rise=0.05"));
  EXPECT_EQ(parts_params_hash(p, "set"), parts_params_hash(by_hand, "set"));
  EXPECT_NE(parts_params_hash(p, "set"), parts_params_hash(PartsParams{}, "set"));
}

TEST(RecordingParamsForParts, AnExplicitSetWins) {
  PartsParams given;
  ASSERT_TRUE(set_parts_param(given, "part_edge_max_rise=1"));
  EXPECT_TRUE(given.regions.edge_max_rise_given);
  EXPECT_EQ(edge_max_rise_source(given, recorded_with(0.05)), EdgeMaxRiseSource::set);
  EXPECT_DOUBLE_EQ(with_recording_params(given, recorded_with(0.05)).regions.edge_max_rise, 1.0);
  ASSERT_TRUE(set_parts_param(given, "part_edge_max_rise=0.08"));
  EXPECT_DOUBLE_EQ(with_recording_params(given, recorded_with(0.05)).regions.edge_max_rise, 0.08);
}

TEST(RecordingParamsForParts, ASessionWithoutItKeepsTodaysBehaviour) {
  session::SessionMetadata old;  // format 1/2: no recording_params
  EXPECT_EQ(edge_max_rise_source(PartsParams{}, old), EdgeMaxRiseSource::defaults);
  EXPECT_DOUBLE_EQ(with_recording_params(PartsParams{}, old).regions.edge_max_rise, 1.0);
  PartsParams given;
  ASSERT_TRUE(set_parts_param(given, "part_edge_max_rise=0.05"));
  EXPECT_DOUBLE_EQ(with_recording_params(given, old).regions.edge_max_rise, 0.05);
  // Other recorders' parameters do not touch the threshold.
  old.recording_params = {{"other", 0.01}};
  EXPECT_DOUBLE_EQ(with_recording_params(PartsParams{}, old).regions.edge_max_rise, 1.0);
  // A negative stored value (the reader checks finiteness only) would drop every edge: not used.
  EXPECT_EQ(edge_max_rise_source(PartsParams{}, recorded_with(-0.5)), EdgeMaxRiseSource::defaults);
  EXPECT_DOUBLE_EQ(with_recording_params(PartsParams{}, recorded_with(-0.5)).regions.edge_max_rise, 1.0);
}

TEST(RecordingParamsForParts, TheEngineRunUsesTheRecordingsValueAndKeysOnIt) {
  // run / eval --method parts and the viewer all go through PartsEngineRun.
  session::Session s;
  s.metadata = recorded_with(0.05);
  const PartsEngineRun from_recording(s, PartsParams{}, "set", {}, /*geometry=*/false);
  EXPECT_DOUBLE_EQ(from_recording.params().regions.edge_max_rise, 0.05);
  PartsParams by_hand;
  ASSERT_TRUE(set_parts_param(by_hand, "part_edge_max_rise=0.05"));
  EXPECT_EQ(from_recording.params_hash(), PartsEngineRun(s, by_hand, "set", {}, false).params_hash());
  PartsParams off;
  ASSERT_TRUE(set_parts_param(off, "part_edge_max_rise=1"));
  const PartsEngineRun set_wins(s, off, "set", {}, false);
  EXPECT_DOUBLE_EQ(set_wins.params().regions.edge_max_rise, 1.0);
  EXPECT_NE(set_wins.params_hash(), from_recording.params_hash());
  session::Session old;
  EXPECT_DOUBLE_EQ(PartsEngineRun(old, PartsParams{}, "set", {}, false).params().regions.edge_max_rise, 1.0);
}

}  // namespace
}  // namespace haptoscope::parts
