// TeamChoice: the faster of the team and one thread takes the windows, the
// other is tried again every probe_every-th window, and a change of speeds
// moves the choice.
#include "polydem/exec/team_choice.hpp"

#include <boost/test/unit_test.hpp>

#include <limits>

using namespace polydem;

namespace {

// Runs `windows` windows at the given speeds [work per s]; returns how many
// went to the team.
int team_windows(TeamChoice& c, int windows, double team_speed, double one_speed) {
  int team = 0;
  for (int w = 0; w < windows; ++w) {
    const bool t = c.team();
    team += t;
    c.record(t, 100.0, 100.0 / (t ? team_speed : one_speed));
  }
  return team;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(core_team_choice)

BOOST_AUTO_TEST_CASE(the_faster_takes_all_but_the_probes) {
  // The first two windows measure both; then the faster one, but for the
  // probes, after 16 windows, then 32, 64, ... up to 64 x 16 while the
  // other stays slower: 16 + 32 + ... + 512 = 1008, and 1024 more is past
  // the 1600 windows.
  TeamChoice c(16);
  BOOST_TEST(team_windows(c, 1602, 2.0, 1.0) == 1602 - 1 - 6);
  TeamChoice d(16);
  BOOST_TEST(team_windows(d, 1602, 1.0, 2.0) == 1 + 6);
  // Backed off to 64 x 4 = 256 windows between probes: 4 + 8 + ... + 128
  // = 252 windows for the first 6, then one in 256.
  TeamChoice e(4);
  const int probes = 10002 - team_windows(e, 10002, 3.0, 1.0) - 1;
  BOOST_TEST(probes == 6 + (10000 - 252) / 256);
}

BOOST_AUTO_TEST_CASE(a_change_of_the_host_is_followed) {
  // The chosen mode is measured at every window, so its slowdown is seen
  // at once; the other's speed-up at the next probe, which then wins and
  // brings the probes back to every probe_every windows.
  TeamChoice c(8);
  team_windows(c, 100, 2.0, 1.0);            // the team faster
  const int team = team_windows(c, 800, 0.5, 1.0);  // now one thread is
  BOOST_TEST(team >= 2);                     // the window that saw it, and a probe
  BOOST_TEST(team <= 1 + 4);                 // probes backed off: 64, 128, 256, 512 windows apart at most
  BOOST_TEST(c.rate(false) == 1.0);
  BOOST_TEST(c.rate(true) == 0.5);
  TeamChoice d(8);
  team_windows(d, 2000, 1.0, 2.0);           // one thread faster; probes backed off to 512 windows
  const int later = team_windows(d, 1000, 4.0, 2.0);  // the team now faster: found at the next probe
  BOOST_TEST(later >= 1000 - 512 - 8);
  BOOST_TEST(d.rate(true) == 4.0);
}

BOOST_AUTO_TEST_CASE(zero_means_always_the_team_and_one_alternates) {
  TeamChoice always(0);
  BOOST_TEST(team_windows(always, 100, 0.1, 10.0) == 100);
  TeamChoice turns(1);
  bool last = false;
  for (int w = 0; w < 10; ++w) {
    const bool t = turns.team();
    BOOST_TEST(t != last);
    last = t;
  }
}

BOOST_AUTO_TEST_CASE(meaningless_timings_are_ignored) {
  TeamChoice c(16);
  c.record(true, 10.0, 0.0);
  c.record(true, 10.0, -1.0);
  c.record(false, 10.0, std::numeric_limits<double>::quiet_NaN());
  c.record(false, std::numeric_limits<double>::infinity(), 1.0);
  BOOST_TEST(c.rate(true) == 0.0);
  BOOST_TEST(c.rate(false) == 0.0);
  BOOST_TEST(c.team());  // nothing measured yet: the team first
}

BOOST_AUTO_TEST_SUITE_END()
