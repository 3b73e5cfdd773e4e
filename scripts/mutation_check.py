#!/usr/bin/env python3
"""Mutation check of the physics tests: break one physics term at a time and check that at least
one test fails. Each mutation is a literal replacement in one library header; the header is
restored afterwards (also on Ctrl-C). Not part of CI (each mutation rebuilds the test suites).

    python3 scripts/mutation_check.py [--build DIR] [--jobs N] [NAME ...]

Prints, per mutation, which test executables fail (a mutation that no test catches is reported
as SURVIVED and makes the script exit 1).
"""
import argparse
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
INC = ROOT / "include" / "rheodem"

# name: (file, original text, mutated text, test executables to run)
MUTATIONS = {
    "no-ut-projection": (
        "contact/spring_dashpot.hpp",
        [("      h.ut -= dot(h.ut, g.n) * g.n;\n", ""), ("      ut = ut - dot(ut, g.n) * g.n;\n", "")],
        ["test_contact", "test_boundary"],
    ),
    "tangential-increment-uses-damping-velocity": (
        "contact/spring_dashpot.hpp",
        [("h.ut += dt * g.vt_step;", "h.ut += dt * g.vt;"), ("ut = ut + dt * g.vt_step;", "ut = ut + dt * g.vt;")],
        ["test_contact", "test_boundary"],
    ),
    "sllod-sign": (
        "integrate/sllod.hpp",
        [("c.x += h * (a.x - 0.5 * g * (c.y + cy_new));", "c.x += h * (a.x + 0.5 * g * (c.y + cy_new));")],
        ["test_boundary", "test_reliability"],
    ),
    "streaming-velocity-sign": (
        "boundary/lees_edwards.hpp",
        [("vec3 relative_streaming_velocity(const vec3& r) const noexcept { return {gdot * r.y, 0, 0}; }",
          "vec3 relative_streaming_velocity(const vec3& r) const noexcept { return {-gdot * r.y, 0, 0}; }")],
        ["test_boundary", "test_reliability"],
    ),
    "end-of-step-streaming-in-history": (
        "contact/force_loop.hpp",
        [("          g.vt_step = g.vt - (dv - lanes::dot(dv, g.n) * g.n);", "          g.vt_step = g.vt;"),
         ("            g.vt_step = g.vt - (dv - dot(dv, g.n) * g.n);", "            g.vt_step = g.vt;")],
        ["test_boundary"],
    ),
    "initialize-advances-history": (
        "simulation.hpp",
        [("    rebuild();\n    compute_forces<false>();\n",
          "    rebuild();\n    evaluate<false, true>(parts.force.data(), parts.torque.data(), wall_force, true);\n")],
        ["test_contact"],
    ),
    # the global order-parameter closure: the ν of the free-volume factor χ, the sign of e in its width
    "op-closure-no-nu-in-chi": (
        "closure/order_parameter_closure.hpp",
        [("(width(mu_p, kstar, e, p) * nu);", "(width(mu_p, kstar, e, p) * phi_c);")],
        ["test_closure"],
    ),
    "op-closure-restitution-sign": (
        "closure/order_parameter_closure.hpp",
        [("std::exp(p.width_restitution * (p.e_ref - e))", "std::exp(p.width_restitution * (e - p.e_ref))")],
        ["test_closure"],
    ),
}


def run(cmd, cwd):
    return subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default=str(ROOT / "build-mutation"))
    ap.add_argument("--jobs", default="2")
    ap.add_argument("names", nargs="*", help="mutations to run (default: all): " + ", ".join(MUTATIONS))
    args = ap.parse_args()
    build = pathlib.Path(args.build)
    if not (build / "CMakeCache.txt").exists():
        r = run(["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release", "-DRHEODEM_BUILD_TESTS=ON",
                 "-DRHEODEM_BUILD_EXAMPLES=ON", "-DRHEODEM_BUILD_BENCH=OFF"], ROOT)
        if r.returncode:
            sys.exit(r.stdout)
    survived = []
    for name in args.names or MUTATIONS:
        rel, edits, tests = MUTATIONS[name]
        path = INC / rel
        original = path.read_text()
        mutated = original
        for a, b in edits:
            if a not in mutated:
                sys.exit(f"{name}: the text to mutate is not in {rel} (update the mutation): {a!r}")
            mutated = mutated.replace(a, b)
        try:
            path.write_text(mutated)
            r = run(["cmake", "--build", str(build), "-j", args.jobs, "--target", *tests], ROOT)
            if r.returncode:
                print(f"{name:45s} does not compile:\n{r.stdout[-2000:]}")
                continue
            failing = [t for t in tests if run([str(build / "tests" / t)], build).returncode != 0]
        finally:
            path.write_text(original)
        print(f"{name:45s} {'caught by ' + ', '.join(failing) if failing else 'SURVIVED'}", flush=True)
        if not failing:
            survived.append(name)
    sys.exit(1 if survived else 0)


if __name__ == "__main__":
    main()
