"""A small team-size sweep in the Random environment, and its efficiency chart (the paper's figure 12).

    python python/examples/team_size_sweep.py [--trials 5] [--out efficiency.png]

Time efficiency T1 / (n Tn) and energy efficiency E1 / En, over trials whose team sizes share their
start cluster (start_seed), as `swarmex reproduce` computes them.
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import swarmex  # noqa: E402


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--trials", type=int, default=5)
    parser.add_argument("--robots", type=int, default=8)
    parser.add_argument("--out", default="efficiency.png")
    args = parser.parse_args()
    teams = list(range(1, args.robots + 1))
    steps = {n: [] for n in teams}
    energy = {n: [] for n in teams}
    for trial in range(args.trials):
        for n in teams:
            r = swarmex.run(env="random", robots=n, seed=100 * trial + n, start_seed=trial)
            steps[n].append(r["steps"])
            energy[n].append(r["energy"])
    time_eff = [100 * sum(steps[1]) / (n * sum(steps[n])) for n in teams]
    energy_eff = [100 * sum(energy[1]) / sum(energy[n]) for n in teams]
    for n, t, e in zip(teams, time_eff, energy_eff):
        print(f"{n} robots: time efficiency {t:5.1f}%, energy efficiency {e:5.1f}%")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(teams, time_eff, marker="o", label="time efficiency")
    ax.plot(teams, energy_eff, marker="s", label="energy efficiency")
    ax.axhline(100, color="grey", linewidth=0.8)
    ax.set_xlabel("robots")
    ax.set_ylabel("%")
    ax.set_title(f"Random environment, {args.trials} trials")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"chart: {args.out}")


if __name__ == "__main__":
    main()
