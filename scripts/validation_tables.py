#!/usr/bin/python3
# The tables of docs/validation.md ("Measured") from a `smawave validate` run's errors.csv:
#   scripts/validation_tables.py OUT/errors.csv [exact|methods|paper|all] [--inelastic]
# exact: the exact scenes (verify_*, fig12) against the reference; methods: the gauge
# cross-correlation speed against front tracking; paper: the viscous paper scenes, MPM against MOL.
# --inelastic: the exact table without the elastic scenes (verify_elastic, fig12), as docs/validation.md
# shows the --full run.
import csv
import sys

EXACT = ("verify_", "fig12")
ELASTIC = ("verify_elastic", "fig12")


def pct(v):
    return "" if v in ("", None) else "%+.2f%%" % (100.0 * float(v))


def num(v, fmt):
    return "" if v in ("", None) else fmt % float(v)


def label(r):
    return "%s (%s)" % (r["quantity"], r["unit"]) if r["unit"] else r["quantity"]


def exact(rows, inelastic):
    print("| scene | quantity | reference | MPM | err | MOL | err | band |")
    print("|---|---|---:|---:|---:|---:|---:|---|")
    for r in rows:
        if not r["scene"].startswith(EXACT) or "xcorr" in r["quantity"] or r["rel_to"] != "reference":
            continue
        if inelastic and r["scene"].startswith(ELASTIC):
            continue
        print("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["scene"], label(r), num(r["reference"], "%.1f"), num(r["mpm"], "%.1f"), pct(r["mpm_rel_error"]),
            num(r["mol"], "%.1f"), pct(r["mol_rel_error"]), r["pass"]))


def methods(rows):
    print("| scene | wave | reference | MPM | MOL | band |")
    print("|---|---|---:|---:|---:|---|")
    for r in rows:
        if "(xcorr vs fronts)" not in r["quantity"]:
            continue
        wave = r["quantity"].replace("speed ", "").replace(" (xcorr vs fronts)", "")
        print("| %s | %s | %s | %s | %s | %s |" % (r["scene"], wave, pct(r["reference_rel_error"]),
                                                   pct(r["mpm_rel_error"]), pct(r["mol_rel_error"]), r["pass"]))


def paper(rows):
    print("| scene | quantity | reference | MPM | MOL | MPM-MOL | band | paper | Bekker |")
    print("|---|---|---:|---:|---:|---:|---|---:|---:|")
    for r in rows:
        if r["scene"].startswith(EXACT) or "xcorr" in r["quantity"]:
            continue
        print("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["scene"], label(r) if r["unit"] else r["quantity"] + " (-)", num(r["reference"], "%.4g"),
            num(r["mpm"], "%.4g"), num(r["mol"], "%.4g"), pct(r["mpm_mol_rel_error"]), r["pass"],
            num(r["paper"], "%.4g"), num(r["bekker"], "%.4g")))


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__ if __doc__ else "usage: validation_tables.py ERRORS.csv [exact|methods|paper|all] [--inelastic]")
    rows = list(csv.DictReader(open(argv[1])))
    what = argv[2] if len(argv) > 2 and not argv[2].startswith("--") else "all"
    inelastic = "--inelastic" in argv
    for name, fn in (("exact", lambda: exact(rows, inelastic)), ("methods", lambda: methods(rows)),
                     ("paper", lambda: paper(rows))):
        if what in (name, "all"):
            fn()
            print()


if __name__ == "__main__":
    main(sys.argv)
