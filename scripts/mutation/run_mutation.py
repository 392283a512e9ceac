#!/usr/bin/env python3
"""make mutation: apply each mutation of scripts/mutation/mutations.txt, one
at a time, to a scratch copy of the tree (build/mutation/tree; the working
tree is never touched), rebuild the suites the mutation names and run them.

  killed      a suite failed (non-zero exit or a crash)
  SURVIVED    every suite passed: a test is missing
  equivalent  every suite passed and the list says why no test can tell
  invalid     the mutant does not compile (counted apart); a build that
              fails otherwise (a generator's own checks) counts as killed
  stale       the 'from' text is not in the file exactly once (the code
              changed: the list must follow it)

Prints one line per mutation and a summary per file
  mutation: FILE killed K survived S equivalent E invalid I
and writes build/mutation/report.md. Exit 0 only when no mutation in
firmware/monitor or firmware/protocol survived unexplained and none is stale.
Environment: MUTATION_ONLY=id1,id2 (a subset), MUTATION_JOBS (make -j, 2).
Host tool (Python 3, standard library)."""
import os
import shutil
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
LIST = os.path.join(ROOT, "scripts", "mutation", "mutations.txt")
OUT = os.path.join(ROOT, "build", "mutation")
TREE = os.path.join(OUT, "tree")
STRICT = ("firmware/monitor/", "firmware/protocol/")


def parse(path):
    muts, cur = [], {}
    with open(path, encoding="utf-8") as f:
        for raw in f.read().split("\n"):
            if raw.startswith("#"):
                continue
            if raw.strip() == "":
                if cur:
                    muts.append(cur)
                cur = {}
                continue
            key, sep, val = raw.partition(": ")
            if not sep:
                sys.exit("mutations.txt: bad line: %r" % raw)
            cur[key] = val
    if cur:
        muts.append(cur)
    for m in muts:
        for k in ("id", "file", "from", "to", "tests"):
            if k not in m:
                sys.exit("mutations.txt: mutation %s lacks '%s'" % (m.get("id", "?"), k))
        m["tests"] = m["tests"].split()
    return muts


def copy_tree():
    """The tracked and untracked sources (not build/, not .git) and the
    host build (mtimes kept, so only what a mutation touches rebuilds)."""
    if os.path.isdir(TREE):
        shutil.rmtree(TREE)
    os.makedirs(TREE)
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, check=True,
                           capture_output=True, text=True).stdout.split("\n")
    for rel in files:
        if not rel or rel.startswith("build/"):
            continue
        src = os.path.join(ROOT, rel)
        if not os.path.isfile(src):
            continue
        dst = os.path.join(TREE, rel)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copy2(src, dst)
    if os.path.isdir(os.path.join(ROOT, "build", "host")):
        shutil.copytree(os.path.join(ROOT, "build", "host"), os.path.join(TREE, "build", "host"), symlinks=True)


def make(targets, log):
    jobs = os.environ.get("MUTATION_JOBS", "2")
    r = subprocess.run(["make", "--no-print-directory", "-j" + jobs] + targets, cwd=TREE, stdout=log,
                       stderr=subprocess.STDOUT)
    return r.returncode == 0


def run_test(name, log):
    env = dict(os.environ)
    env["UBSAN_OPTIONS"] = "halt_on_error=1"
    env["ASAN_OPTIONS"] = "halt_on_error=1"
    try:
        r = subprocess.run([os.path.join("build", "host", "tests", name)], cwd=TREE, stdout=log,
                           stderr=subprocess.STDOUT, timeout=600, env=env)
        return r.returncode == 0
    except subprocess.TimeoutExpired:
        return False


def main():
    muts = parse(LIST)
    only = [x for x in os.environ.get("MUTATION_ONLY", "").split(",") if x]
    if only:
        muts = [m for m in muts if m["id"] in only]
    os.makedirs(OUT, exist_ok=True)
    t0 = time.time()
    print("mutation: copying the tree to %s" % os.path.relpath(TREE, ROOT), flush=True)
    copy_tree()
    suites = sorted({t for m in muts for t in m["tests"]})
    targets = ["build/host/tests/" + t for t in suites]
    with open(os.path.join(OUT, "baseline.log"), "w") as log:
        if not make(targets, log):
            print("mutation: FAIL: the unmutated suites do not build (build/mutation/baseline.log)")
            return 2
        bad = [t for t in suites if not run_test(t, log)]
    if bad:
        print("mutation: FAIL: the unmutated suites fail: %s (build/mutation/baseline.log)" % " ".join(bad))
        return 2
    print("mutation: baseline: %d suites pass unmutated" % len(suites), flush=True)
    results = []
    for m in muts:
        path = os.path.join(TREE, m["file"])
        with open(path, encoding="utf-8") as f:
            orig = f.read()
        n = orig.count(m["from"])
        nth = int(m.get("occurrence", "0"))
        if nth > 0 and n >= nth:
            n = 1  # the Nth of several, by position
        if n != 1:
            results.append((m, "stale", "'from' found %d times" % n))
            print("mutation: %-26s %-40s stale ('from' found %d times)" % (m["id"], m["file"], n), flush=True)
            continue
        logp = os.path.join(OUT, m["id"] + ".log")
        with open(logp, "w") as log:
            with open(path, "w", encoding="utf-8") as f:
                at = -1
                for _ in range(max(nth, 1)):
                    at = orig.index(m["from"], at + 1)
                f.write(orig[:at] + m["to"] + orig[at + len(m["from"]):])
            try:
                if not make(["build/host/tests/" + t for t in m["tests"]], log):
                    # a compiler error: not a valid mutant; any other build
                    # failure is a check of the build refusing it (e.g.
                    # ig-mapgen's own checks regenerating the map with it)
                    log.flush()
                    with open(logp, encoding="utf-8", errors="replace") as lf:
                        compile_error = ": error: " in lf.read()
                    if compile_error:
                        verdict, by = "invalid", "does not compile"
                    else:
                        verdict, by = "killed", "the build's checks (see %s)" % os.path.relpath(logp, ROOT)
                else:
                    verdict, by = "SURVIVED", ""
                    for t in m["tests"]:
                        if not run_test(t, log):
                            verdict, by = "killed", t
                            break
                    if verdict == "SURVIVED" and "equivalent" in m:
                        verdict, by = "equivalent", m["equivalent"]
            finally:
                with open(path, "w", encoding="utf-8") as f:
                    f.write(orig)
                now = time.time() + 1.0
                os.utime(path, (now, now))  # newer than the mutant's objects: rebuilt next time
        results.append((m, verdict, by))
        print("mutation: %-26s %-40s %s%s" % (m["id"], m["file"], verdict, (" (" + by + ")") if by else ""),
              flush=True)
    files = sorted({m["file"] for m, _, _ in results})
    lines = ["# Mutation report (make mutation)", "",
             "Each mutation of `scripts/mutation/mutations.txt` applied alone to a scratch copy; "
             "the suites it names rebuilt and run.", "",
             "| id | file | change | result |", "|---|---|---|---|"]
    for m, v, by in results:
        lines.append("| %s | %s | `%s` -> `%s` | %s%s |" % (m["id"], m["file"], m["from"].strip(), m["to"].strip(), v,
                                                         (" (" + by + ")") if by else ""))
    lines += ["", "| file | killed | survived | equivalent | invalid | stale |", "|---|---|---|---|---|---|"]
    rc = 0
    for fn in files:
        c = {k: sum(1 for m, v, _ in results if m["file"] == fn and v == k)
             for k in ("killed", "SURVIVED", "equivalent", "invalid", "stale")}
        lines.append("| %s | %d | %d | %d | %d | %d |" % (fn, c["killed"], c["SURVIVED"], c["equivalent"], c["invalid"],
                                                        c["stale"]))
        print("mutation: %s killed %d survived %d equivalent %d invalid %d stale %d"
              % (fn, c["killed"], c["SURVIVED"], c["equivalent"], c["invalid"], c["stale"]))
        if c["stale"] or (fn.startswith(STRICT) and c["SURVIVED"]):
            rc = 1
    tot = {k: sum(1 for _, v, _ in results if v == k) for k in ("killed", "SURVIVED", "equivalent", "invalid", "stale")}
    summary = ("mutation: total %d mutations: killed %d, survived %d, equivalent %d, invalid %d, stale %d (%.0f s)"
               % (len(results), tot["killed"], tot["SURVIVED"], tot["equivalent"], tot["invalid"], tot["stale"],
                  time.time() - t0))
    lines += ["", summary.replace("mutation: ", "")]
    tmp = os.path.join(OUT, "report.md.tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, os.path.join(OUT, "report.md"))
    print(summary)
    print("mutation: report in build/mutation/report.md")
    return rc


if __name__ == "__main__":
    sys.exit(main())
