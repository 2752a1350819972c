"""bench/run's N-scaling table and plot (no benchmark is run: the tables are synthetic), and its
input errors (exit code 2, the value named)."""
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BENCH = os.path.join(ROOT, "bench", "run")
COLUMNS = ("code,threads,particles,fixed_particles,steps,repeat,seconds,particle_steps_per_second,"
           "ns_per_particle_step,peak_rss_bytes,rss_bytes_per_particle")


def bench(*args):
    return subprocess.run([sys.executable, BENCH, "--no-build", *args], capture_output=True, text=True)


class ScalingTable(unittest.TestCase):
    def write(self, rows, header=COLUMNS):
        fd, path = tempfile.mkstemp(suffix=".csv")
        with os.fdopen(fd, "w") as f:
            f.write("# synthetic table\n" + header + "\n" + "\n".join(rows) + "\n")
        self.addCleanup(os.remove, path)
        return path

    def test_ratios_to_the_smallest_n_and_the_plot(self):
        # demix: medians 100 ns at 8 k (runs 90, 100, 110) and 115 ns at 1 M: ratio 1.15; LAMMPS 2.00.
        rows = []
        for rep, ns in enumerate((90.0, 100.0, 110.0)):
            rows.append(f"demix,1,8089,1200,1000,{rep + 1},1,{1e9 / ns},{ns},56000000,6000")
        rows.append("demix,1,1003036,148800,200,1,1,8.7e6,115.0,645000000,560")
        rows.append("lammps,1,8089,1200,100,1,1,5e6,200.0,38000000,4100")
        rows.append("lammps,1,1003036,148800,20,1,1,2.5e6,400.0,700000000,606")
        path = self.write(rows)
        out = os.path.splitext(path)[0] + ".svg"
        self.addCleanup(lambda: os.path.exists(out) and os.remove(out))
        r = bench("--plot-from", path, "--plot", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = {tuple(l.split()[:2]): l.split() for l in r.stdout.splitlines() if l.split()[:1] in (["demix"], ["lammps"])}
        self.assertEqual(lines[("demix", "8089")][3:6], ["90.0", "100.0", "1.00"])  # min, median, ratio
        self.assertEqual(lines[("demix", "1003036")][5], "1.15")
        self.assertEqual(lines[("lammps", "1003036")][5], "2.00")
        self.assertEqual(lines[("demix", "1003036")][6], "560")
        with open(out) as f:
            self.assertIn("<svg", f.read())

    def test_a_table_without_the_columns_is_refused(self):
        path = self.write(["demix,1,8089"], header="code,threads,particles")
        r = bench("--plot-from", path)
        self.assertEqual(r.returncode, 2)
        self.assertIn(path, r.stderr)
        self.assertIn("missing fixed_particles", r.stderr)


class InputErrors(unittest.TestCase):
    def check(self, args, message):
        r = bench(*args)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn(message, r.stderr)

    def test_bad_scaling_sizes(self):
        self.check(["--scaling", "8080,abc"], "--scaling '8080,abc': expected comma-separated particle counts")
        self.check(["--scaling", "50"], "of at least 100")

    def test_unknown_peer(self):
        self.check(["--scaling-peers", "gromacs"], "peer 'gromacs': no bench/peer/gromacs")

    def test_bad_skin_for(self):
        self.check(["--skin-for", "lammps=-1"], "--skin-for 'lammps=-1': expected CODE=SKIN")

    def test_missing_table(self):
        self.check(["--plot-from", "/nonexistent/scaling.csv"], "no such file")


if __name__ == "__main__":
    unittest.main()
