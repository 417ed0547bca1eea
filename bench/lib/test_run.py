"""Tests of bench/run's own logic: its options, its ratios and the tables it writes.

They need no peer and no shadekit binary (the measuring itself is exercised by running the
benchmark). Run with `python3 -m unittest discover -s bench/lib -p 'test_*.py'`, as
scripts/test.sh does.
"""

import contextlib
import io
import tempfile
import unittest

import run


class Options(unittest.TestCase):
    def test_the_default_run_is_the_full_canonical_one(self):
        a = run.parse_args([])
        self.assertTrue(a.canonical)
        self.assertEqual((a.frames, a.warmup, a.warmup_ms, a.rounds), (20, 3, 500, 3))
        self.assertEqual(a.sizes, [(512, 512), (1920, 1080), (3840, 2160)])
        self.assertEqual(a.renderers, run.RENDERERS)

    def test_a_quick_or_filtered_run_is_not_canonical(self):
        quick = run.parse_args(["--quick"])
        self.assertFalse(quick.canonical)
        self.assertEqual((quick.frames, quick.warmup, quick.warmup_ms, quick.rounds), (5, 1, 200, 1))
        self.assertEqual(quick.sizes, [(512, 512), (1920, 1080)])
        for argv in (["--scenes", "bunny"], ["--sizes", "512"], ["--renderers", "shadekit"], ["--frames", "10"],
                     ["--warmup-ms", "0"], ["--rounds", "1"]):
            self.assertFalse(run.parse_args(argv).canonical, argv)

    def test_sizes_by_name_alias_or_width_by_height(self):
        a = run.parse_args(["--sizes", "4k, 1080p,640x480"])
        self.assertEqual(a.sizes, [(3840, 2160), (1920, 1080), (640, 480)])

    def test_renderers_keep_the_harness_order_whatever_order_they_are_given_in(self):
        a = run.parse_args(["--renderers", "threejs,shadekit"])
        self.assertEqual(a.renderers, ["shadekit", "threejs"])

    def test_bad_options_are_refused_with_status_2(self):
        for argv in (["--sizes", "big"], ["--renderers", "swiftshader"], ["--frames", "0"], ["--warmup", "-1"],
                     ["--rounds", "0"]):
            with contextlib.redirect_stderr(io.StringIO()) as err, self.assertRaises(SystemExit) as refused:
                run.parse_args(argv)
            self.assertEqual(refused.exception.code, 2, argv)
            self.assertIn("bench/run: error:", err.getvalue(), argv)


def frame(ms, **extra):
    return {"median_ms": ms, **extra}


class Ratios(unittest.TestCase):
    def test_a_ratio_is_the_peers_time_over_shadekits(self):
        self.assertAlmostEqual(run.ratio(frame(30.0), frame(10.0)), 3.0)
        self.assertEqual(run.fmt_ratio(run.ratio(frame(30.0), frame(10.0))), "3.00×")

    def test_renderers_timed_in_the_same_rounds_are_compared_round_by_round(self):
        # The 23:41 run's sphere-250k at 1080p: shadekit fast in two rounds, llvmpipe slow in two
        # others. The rounds' ratios are 3.38, 6.30 and 3.08: their median, not 75.0 ÷ 11.9.
        sk = frame(11.911, rounds_ms=[11.77, 11.911, 24.499])
        lp = frame(75.038, rounds_ms=[39.829, 75.038, 75.533])
        self.assertAlmostEqual(run.ratio(lp, sk), 39.829 / 11.77)
        # One round of either (three.js, a long llvmpipe case): the ratio of the medians.
        self.assertAlmostEqual(run.ratio(frame(100.0), sk), 100.0 / 11.911)
        self.assertAlmostEqual(run.ratio(frame(2000.0, rounds_ms=[2000.0]), sk), 2000.0 / 11.911)

    def test_no_ratio_without_both_times(self):
        for a, b in ((None, frame(1.0)), (frame(1.0), None), ({"error": "x"}, frame(1.0)), (frame(1.0), frame(0.0))):
            self.assertIsNone(run.ratio(a, b))
        self.assertEqual(run.fmt_ratio(None), "—")

    def test_times_and_triangle_counts_are_written_to_three_figures(self):
        self.assertEqual(run.fmt_ms(frame(5.164)), "5.16")
        self.assertEqual(run.fmt_ms(frame(38.71)), "38.7")
        self.assertEqual(run.fmt_ms({"error": "boom"}), "error")
        self.assertEqual(run.fmt_ms(None), "—")
        self.assertEqual(run.fmt_tris(3674), "3.7 k")
        self.assertEqual(run.fmt_tris(2_048_000), "2.05 M")
        self.assertEqual(run.fmt_tris(80), "80")


class Rounds(unittest.TestCase):
    def test_a_renderers_time_is_the_median_of_its_rounds_medians(self):
        reports = [frame(9.0, min_ms=8.0, max_ms=12.0, prepare_ms=1.0, peak_rss_bytes=5),
                   frame(5.0, min_ms=4.5, max_ms=6.0, prepare_ms=2.0, peak_rss_bytes=7),
                   frame(6.0, min_ms=5.5, max_ms=7.0, prepare_ms=3.0, peak_rss_bytes=6)]
        m = run.merge_rounds(reports)
        self.assertEqual(m["median_ms"], 6.0)
        self.assertEqual(m["rounds_ms"], [9.0, 5.0, 6.0])
        self.assertEqual((m["min_ms"], m["max_ms"], m["peak_rss_bytes"]), (4.5, 12.0, 7))
        # The other fields from the middle round (6.0 ms), the reports themselves unchanged.
        self.assertEqual(m["prepare_ms"], 3.0)
        self.assertEqual(reports[2]["median_ms"], 6.0)
        self.assertNotIn("rounds_ms", reports[2])

    def test_each_stage_time_is_the_median_of_its_rounds(self):
        stages = lambda tiles, setup: {"setup": setup, "tiles": tiles}  # noqa: E731
        m = run.merge_rounds([frame(9.0, min_ms=8.0, max_ms=9.5, stages_ms=stages(7.0, 1.0)),
                              frame(5.0, min_ms=4.0, max_ms=6.0, stages_ms=stages(4.0, 0.5)),
                              frame(6.0, min_ms=5.0, max_ms=7.0, stages_ms=stages(3.0, 2.0))])
        self.assertEqual(m["stages_ms"], {"setup": 1.0, "tiles": 4.0})
        # A round without them (an older binary): none.
        self.assertNotIn("stages_ms", run.merge_rounds([frame(1.0, min_ms=1.0, max_ms=1.0, stages_ms=stages(1.0, 0.1)),
                                                        frame(2.0, min_ms=2.0, max_ms=2.0)]))

    def test_the_machines_speed_ups_are_the_medians_of_the_rounds(self):
        m = run.merge_rounds([frame(9.0, min_ms=8.0, max_ms=9.5, machine_speedup=2.0, machine_memory_speedup=1.1),
                              frame(5.0, min_ms=4.0, max_ms=6.0, machine_speedup=1.7, machine_memory_speedup=1.9),
                              frame(6.0, min_ms=5.0, max_ms=7.0, machine_speedup=1.8, machine_memory_speedup=2.0)])
        # Each one's median of the three: the memory figure's (1.9) is not the middle round's
        # (6.0 ms: 2.0), and the arithmetic one keeps its three rounds.
        self.assertEqual((m["machine_speedup"], m["machine_speedup_rounds"]), (1.8, [2.0, 1.7, 1.8]))
        self.assertEqual(m["machine_memory_speedup"], 1.9)
        m = run.merge_rounds([frame(9.0, min_ms=8.0, max_ms=9.5, machine_speedup=1.9),
                              frame(5.0, min_ms=4.0, max_ms=6.0, machine_speedup=1.6)])
        self.assertEqual(m["machine_speedup"], 1.75)
        # A round without the probe's figure: none for the case (the middle round's is not kept).
        m = run.merge_rounds([frame(9.0, min_ms=8.0, max_ms=9.5),
                              frame(5.0, min_ms=4.0, max_ms=6.0, machine_speedup=2.0)])
        self.assertNotIn("machine_speedup", m)

    def test_an_even_number_of_rounds_averages_the_middle_two(self):
        m = run.merge_rounds([frame(4.0, min_ms=3.0, max_ms=5.0), frame(2.0, min_ms=1.0, max_ms=2.5)])
        self.assertEqual(m["median_ms"], 3.0)

    def test_an_error_in_any_round_is_the_result(self):
        self.assertEqual(run.merge_rounds([frame(1.0, min_ms=1.0, max_ms=1.0), {"error": "lost"}]), {"error": "lost"})

    def test_a_round_that_took_long_is_not_repeated(self):
        # 20 + 3 frames: 1.3 s a frame is 29.9 s, 1.31 s 30.1 s (over LONG_ROUND_S = 30).
        self.assertFalse(run.one_round_is_enough(frame(1300.0, frames=20, warmup_frames=3)))
        self.assertTrue(run.one_round_is_enough(frame(1310.0, frames=20, warmup_frames=3)))
        self.assertTrue(run.one_round_is_enough({"error": "context lost"}))
        # One round of a case: its time is that round's, and no ratio range.
        m = run.merge_rounds([frame(6000.0, min_ms=5900.0, max_ms=6100.0)])
        self.assertEqual((m["median_ms"], m["rounds_ms"]), (6000.0, [6000.0]))
        self.assertIsNone(run.round_ratios(m, frame(100.0, rounds_ms=[100.0, 90.0, 95.0])))

    def test_ratios_by_round_pair_the_rounds_taken_together(self):
        peer, sk = frame(30.0, rounds_ms=[30.0, 24.0, 40.0]), frame(10.0, rounds_ms=[10.0, 12.0, 10.0])
        self.assertEqual(run.round_ratios(peer, sk), [3.0, 2.0, 4.0])
        self.assertEqual(run.fmt_range(run.round_ratios(peer, sk)), "2.00–4.00×")
        for a, b in ((frame(3.0, rounds_ms=[3.0]), frame(1.0, rounds_ms=[1.0])), (frame(3.0), sk), (None, sk),
                     ({"error": "x"}, sk)):
            self.assertIsNone(run.round_ratios(a, b))
        self.assertEqual(run.fmt_range(None), "—")


class HostSteal(unittest.TestCase):
    def test_the_stolen_share_is_read_from_the_first_line_of_proc_stat(self):
        with tempfile.TemporaryDirectory() as d:
            stat = f"{d}/stat"
            # user nice system idle iowait irq softirq steal guest guest_nice (guest is in user).
            with open(stat, "w") as f:
                f.write("cpu  600 10 100 250 20 0 10 10 50 0\ncpu0 300 5 50 125 10 0 5 5 25 0\n")
            self.assertEqual(run.cpu_ticks(stat), (10, 1000))
            with open(stat, "w") as f:
                f.write("cpu  600 10 100 250 20 0 10\n")
            self.assertIsNone(run.cpu_ticks(stat), "no steal field")
            self.assertIsNone(run.cpu_ticks(f"{d}/missing"))
        self.assertEqual(run.steal_share((10, 1000), (40, 1200)), 0.15)
        self.assertIsNone(run.steal_share(None, (40, 1200)))
        self.assertIsNone(run.steal_share((10, 1000), (10, 1000)), "no tick passed")

    @staticmethod
    def attempts(*steal_percent, **report):
        """take_round over attempts whose host steal is `steal_percent` in turn; (kept report,
        attempts made)."""
        readings = iter(t for p in steal_percent for t in ((0, 0), (p, 100)))
        made = []

        def take():
            made.append(len(made))
            return frame(10.0 + len(made), frames=20, warmup_frames=3, **report)

        return run.take_round(take, ticks=lambda: next(readings)), len(made)

    def test_a_round_the_host_stole_little_from_is_kept(self):
        kept, made = self.attempts(10)
        self.assertEqual((kept["median_ms"], kept["host_steal"], kept["retaken"], made), (11.0, 0.1, 0, 1))

    def test_a_stolen_round_is_taken_again_and_the_least_stolen_attempt_kept(self):
        kept, made = self.attempts(30, 4)
        self.assertEqual((kept["median_ms"], kept["host_steal"], kept["retaken"], made), (12.0, 0.04, 1, 2))
        # At most RETAKES times: the second of three stolen attempts is the least stolen.
        kept, made = self.attempts(30, 12, 25, 1)
        self.assertEqual((kept["median_ms"], kept["host_steal"], kept["retaken"], made), (12.0, 0.12, 2, 3))

    def test_a_long_round_or_an_error_or_no_figure_is_not_taken_again(self):
        readings = iter([(0, 0), (50, 100)])
        kept = run.take_round(lambda: frame(1400.0, frames=20, warmup_frames=3), ticks=lambda: next(readings))
        self.assertEqual((kept["host_steal"], kept["retaken"]), (0.5, 0))
        # An error is the round at once, however much was stolen (half the ticks here).
        calls = []
        self.assertEqual(run.take_round(lambda: calls.append(1) or {"error": "lost"},
                                        ticks=lambda: (len(calls) * 50, len(calls) * 100)), {"error": "lost"})
        self.assertEqual(len(calls), 1)
        self.assertEqual(run.take_round(lambda: frame(5.0), ticks=lambda: None), frame(5.0))

    def test_a_renderers_rounds_keep_their_steal_and_count_the_retakes(self):
        m = run.merge_rounds([frame(9.0, min_ms=8.0, max_ms=9.5, host_steal=0.02, retaken=1),
                              frame(5.0, min_ms=4.0, max_ms=6.0, host_steal=0.07),
                              frame(6.0, min_ms=5.0, max_ms=7.0, host_steal=0.0, retaken=2)])
        self.assertEqual((m["host_steal_rounds"], m["retaken"]), ([0.02, 0.07, 0.0], 3))
        self.assertNotIn("host_steal", m)
        m = run.merge_rounds([frame(9.0, min_ms=8.0, max_ms=9.5, host_steal=0.02), frame(5.0, min_ms=4.0, max_ms=6.0)])
        self.assertNotIn("host_steal_rounds", m)


class Probe(unittest.TestCase):
    def test_the_probe_builds_and_reports_the_median_of_its_pairs(self):
        import json
        import os
        import subprocess

        cc = run.c_compiler()
        if cc is None:
            self.skipTest("no C compiler")
        with tempfile.TemporaryDirectory() as d:
            exe = f"{d}/probe"
            subprocess.run([cc, "-O2", "-Wall", "-Wextra", "-Werror", "-pthread", "-o", exe, str(run.PROBE_SOURCE)],
                           check=True)
            line = json.loads(subprocess.run([exe, "3", "1"], capture_output=True, text=True, check=True).stdout)
            self.assertEqual(line["pairs"], 3)
            self.assertEqual(line["threads"], len(os.sched_getaffinity(0)))
            # The figures themselves are the machine's (a busy host moves them either way):
            # only their form, and that the harness finds what it reads.
            for k in run.MACHINE.values():
                self.assertLessEqual(line[f"{k}_min"], line[k])
                self.assertLessEqual(line[k], line[f"{k}_max"])
                self.assertGreater(line[f"{k}_min"], 0.0)
            bad = subprocess.run([exe, "0"], capture_output=True, text=True)
            self.assertEqual(bad.returncode, 2)
            self.assertIn("usage", bad.stderr)


def results():
    """A run's results as `main` assembles them, for two cases."""
    mib = run.MIB
    phong = {
        "scene": "bunny", "width": 1920, "height": 1080, "triangles": 3674, "shading": "phong",
        "vertex_bytes": mib, "frame_bytes": 2 * mib, "budget_bytes": 5 * mib,
        "shadekit": frame(5.0, threads=2, peak_rss_bytes=6 * mib, prepare_ms=2.0, rounds_ms=[5.0, 4.0, 6.0],
                          host_steal_rounds=[0.01, 0.03, 0.02], retaken=1,
                          stages_ms={"vertex": 0.02, "setup": 0.05, "vertex_lighting": 0.0, "binning": 0.04,
                                     "tiles": 4.7, "other": 0.01}),
        "shadekit-1": frame(9.5, machine_speedup=1.97, machine_memory_speedup=1.42,
                            stages_ms={"vertex": 0.03, "setup": 0.09, "vertex_lighting": 0.0, "binning": 0.07,
                                       "tiles": 9.2, "other": 0.01}),
        "llvmpipe": frame(15.0, upload_ms=1.0, first_frame_ms=30.0, rounds_ms=[15.0, 14.0, 21.0],
                          host_steal_rounds=[0.0, 0.094, 0.02]),
        "threejs": frame(30.0, fetch_ms=10.0, parse_ms=5.0, first_frame_ms=80.0, host_steal=0.06),
    }
    gouraud = {
        "scene": "bunny-gouraud", "width": 512, "height": 512, "triangles": 3674, "shading": "gouraud",
        "vertex_bytes": mib, "frame_bytes": mib, "budget_bytes": 4 * mib,
        # Over the budget once the process's own memory is taken off.
        "shadekit": frame(1.0, threads=2, peak_rss_bytes=7 * mib, prepare_ms=1.5),
        # No probe in this run's rounds.
        "shadekit-1": frame(1.8),
        "llvmpipe": {"error": "context lost"},
    }
    return {
        "shadekit_baseline_rss_bytes": 2 * mib,
        "settings": {"frames": 20, "warmup": 3, "warmup_ms": 500, "rounds": 3, "renderers": run.RENDERERS, "quick": False},
        "cases": [phong, gouraud],
        "cli": {"command": "shadekit render …", "runs": 20, "median_ms": 8.3, "min_ms": 7.9, "max_ms": 10.6},
        "notes": ["a note"],
    }


class Tables(unittest.TestCase):
    def setUp(self):
        self.md = run.tables(results()).splitlines()

    def row(self, first_cells):
        rows = [line for line in self.md if line.startswith(first_cells)]
        self.assertEqual(len(rows), 2, f"{first_cells}: a timing row and a memory row")
        return [c.strip() for c in rows[0].split("|")[1:-1]], [c.strip() for c in rows[1].split("|")[1:-1]]

    def test_a_case_row_has_each_renderers_time_and_the_ratios_to_shadekit(self):
        timing, memory = self.row("| bunny | 1920×1080 |")
        # llvmpipe ÷ shadekit round by round: 3.00, 3.50 and 3.50, whose median is 3.50.
        self.assertEqual(timing, ["bunny", "1920×1080", "3.7 k", "5.00", "9.50", "15.0", "30.0", "3.50×", "3.00–3.50×",
                                  "6.00×", "1.90×", "1.97×", "1.42×", "9 %"])
        # Net of the process's own 2 MiB: 4 MiB, within the 5 MiB budget.
        self.assertEqual(memory[5:10], ["6.0 (4.0)", "yes", "2.0", "1.0 + 30.0", "15.0 + 80.0"])

    def test_gouraud_has_no_threejs_time_and_an_error_is_reported(self):
        timing, memory = self.row("| bunny-gouraud | 512×512 |")
        self.assertEqual(timing[5:10], ["error", "n/a¹", "—", "—", "—"])
        self.assertEqual(timing[10:14], ["1.80×", "—", "—", "—"])
        # 7 − 2 = 5 MiB net against a 4 MiB budget.
        self.assertEqual(memory[5:7], ["7.0 (5.0)", "**no**"])
        self.assertIn("- bunny-gouraud 512x512 llvmpipe: context lost", self.md)

    def test_the_host_steal_of_a_case_is_its_most_stolen_round(self):
        case = results()["cases"][0]
        self.assertEqual(run.case_steal(case), 0.094)
        case["threejs"]["host_steal"] = 0.11  # three.js's one round, not merged
        self.assertEqual(run.case_steal(case), 0.11)
        self.assertIsNone(run.case_steal(results()["cases"][1]))

    def test_the_1080p_frames_stages_with_all_threads_and_one(self):
        header = self.md.index("| scene | vertex | set-up | vertex lighting | binning | tiles | other |")
        end = self.md.index("", header)
        rows = self.md[header + 2:end]
        self.assertEqual(len(rows), 1, "only the 1080p case, which has stage times")
        cells = [c.strip() for c in rows[0].split("|")[1:-1]]
        # A stage under 0.05 ms gets no speed-up: its clock readings are most of it.
        self.assertEqual(cells, ["bunny", "0.02 / 0.03", "0.05 / 0.09 (1.80×)", "0.00 / 0.00", "0.04 / 0.07",
                                 "4.70 / 9.20 (1.96×)", "0.01 / 0.01"])

    def test_the_cli_time_and_the_notes_follow_the_tables(self):
        text = "\n".join(self.md)
        self.assertIn("median 8.3 ms (min 7.9, max 10.6) over 20 runs", text)
        self.assertIn("shadekit = all threads (2)", text)
        self.assertIn("the median of 3 rounds' medians", text)
        self.assertIn("1 round was taken again in this run", text)
        self.assertEqual(self.md[-1], "- a note")


if __name__ == "__main__":
    unittest.main()
