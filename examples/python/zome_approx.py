"""Approximate a closed surface by a Zometool model (Chapter 9) and print its parts list.

    PYTHONPATH=build/python python3 examples/python/zome_approx.py [MESH] [--nodes N]
        [--seconds S] [-o model.zome.json]

Without MESH it uses the built-in torus. The model is checked exactly (facet.zome.check) and
written in facet's .zome.json (also .vef for vZome, by the extension of -o).
"""
import argparse

import facet


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", nargs="?", help="closed triangle mesh (default: the built-in torus)")
    parser.add_argument("--nodes", type=int, default=150, help="about this many initial nodes")
    parser.add_argument("--seconds", type=float, default=20, help="annealing time limit")
    parser.add_argument("-o", "--output", default="model.zome.json")
    args = parser.parse_args()
    mesh = facet.read(args.mesh) if args.mesh else facet.generate("torus")

    def progress(stage, fraction):
        line = f"{stage:10s} {100 * fraction:5.1f} %" if fraction >= 0 else f"{stage:18s}"
        print("\r" + line, end="", flush=True)

    model, report = facet.zome.approx(mesh, nodes=args.nodes, time_limit=args.seconds, progress=progress)
    print()
    energy = report["energy"]
    print(f"{model!r}: genus {report['genus']['output']}, E {energy['initial']['E']:.4g} -> "
          f"{energy['final']['E']:.4g}, RMS distance {100 * report['distance']['final']['rms_relative_to_bbox_diagonal']:.2f} % "
          f"of the diagonal, {report['annealing']['status']}")
    print("zome check:", "valid" if facet.zome.check(model)["valid"] else "INVALID")
    for part, count in sorted(facet.zome.bom(model).items()):
        print(f"  {part:5s} {count}")
    facet.zome.write(args.output, model)
    print("wrote", args.output)


if __name__ == "__main__":
    main()
