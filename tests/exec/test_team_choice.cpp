// TeamChoice: the faster of the team and one thread takes the windows, the
// other is tried again every probe_every-th window, and a change of speeds
// moves the choice.
#include "polydem/exec/executor.hpp"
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
  // The first two windows measure both (one thread first); then the faster one, but for the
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
  BOOST_TEST(!c.team());  // nothing measured yet: one thread first
  BOOST_TEST(c.trial());
}

BOOST_AUTO_TEST_CASE(first_measurements_and_probes_are_trials_that_may_end_early) {
  TeamChoice c(4);
  BOOST_TEST(!c.team());  // one thread first: it never waits for a core it lacks
  BOOST_TEST(c.trial());
  BOOST_TEST(!c.losing(false, 1.0, 1.0, 0.5));  // nothing to lose against yet
  c.record(false, 100.0, 1.0);             // one thread: 100 per s
  BOOST_TEST(c.team());
  BOOST_TEST(c.trial());
  BOOST_TEST(c.losing(true, 49.0, 1.0, 0.5));   // under half the other's rate
  BOOST_TEST(!c.losing(true, 51.0, 1.0, 0.5));
  BOOST_TEST(c.losing(true, 89.0, 1.0, 0.9));
  c.record(true, 10.0, 1.0);               // the team ten times slower
  for (int w = 0; w < 3; ++w) {            // then one thread, not trials
    BOOST_TEST(!c.team());
    BOOST_TEST(!c.trial());
    BOOST_TEST(!c.losing(false, 1.0, 1.0, 0.9));
    c.record(false, 100.0, 1.0);
  }
  BOOST_TEST(c.team());                    // the probe after 4 windows
  BOOST_TEST(c.trial());
  c.record(true, 10.0, 1.0);
  BOOST_TEST(!c.team());
  BOOST_TEST(!c.trial());
}

BOOST_AUTO_TEST_SUITE_END()

// The Executor's windows around the choice: a trial is a quarter window,
// timed every kTrialChunk steps, and a losing team trial ends after one
// chunk, so that a team lacking a core costs a few of its slow steps.
BOOST_AUTO_TEST_SUITE(exec_windows)

BOOST_AUTO_TEST_CASE(a_losing_trial_ends_after_one_chunk) {
  Executor e(2, 16);
  constexpr std::uint64_t chunk = Executor::kTrialChunk;
  BOOST_TEST(!e.window_team(256));  // one thread's trial
  std::uint64_t steps = 0;
  while (e.window_team(256) == false && steps < 1000) {
    const std::uint64_t c = e.window_chunk();
    BOOST_TEST(c <= chunk);
    e.window_add(c, static_cast<double>(c), 0.01 * static_cast<double>(c));  // 100 steps per s
    steps += c;
  }
  BOOST_TEST(steps == 64u);  // a quarter of 256
  BOOST_TEST(e.window_chunk() == chunk);  // the team's trial
  e.window_add(chunk, static_cast<double>(chunk), 0.1 * static_cast<double>(chunk));  // 10 per s
  BOOST_TEST(!e.window_team(256));  // ended at once; one thread again, a whole window at a time
  BOOST_TEST(e.window_chunk() == 256u);
  e.window_add(256, 256.0, 2.56);
  BOOST_TEST(e.use().team == chunk);
  BOOST_TEST(e.use().one_thread == 64u + 256u);
}

BOOST_AUTO_TEST_CASE(a_trial_behind_by_a_tenth_ends_after_a_quarter_and_short_windows_are_not_timed) {
  Executor e(2, 16);
  e.window_team(256);
  e.window_add(64, 64.0, 0.64);      // one thread: 100 per s
  BOOST_TEST(e.window_team(256));    // the team's trial
  for (int k = 0; k < 3; ++k) e.window_add(4, 4.0, 0.05);  // 80 per s: not under half
  BOOST_TEST(e.window_team(256));    // still its window: 12 of its 64 steps
  e.window_add(4, 4.0, 0.05);        // 16 steps at 0.8 of the other
  BOOST_TEST(!e.window_team(256));   // done; one thread faster
  BOOST_TEST(e.use().team == 16u);
  e.window_close();
  Executor f(2, 16);
  f.window_team(256);
  f.window_add(64, 64.0, 0.64);
  f.window_team(256);
  for (int k = 0; k < 16; ++k) f.window_add(4, 4.0, 0.042);  // 95 per s: within a tenth, the whole trial
  BOOST_TEST(f.use().team == 64u);
  BOOST_TEST(!f.window_team(256));   // one thread still faster
  f.window_add(3, 3.0, 0.03);
  f.window_close();                  // 3 steps of 256: not a measure
  BOOST_TEST(!f.window_team(256));
  f.window_close();
  BOOST_TEST(f.use().team == 64u);
}

BOOST_AUTO_TEST_SUITE_END()
