"""Steps the Gymnasium environment with random actions (it trains nothing): a team of three in the
Maze, each robot taking a random move (or staying) every step, until the maze is explored or the
step limit is reached.

    python python/examples/random_gym.py [--steps 3000]
"""

import argparse

from swarmex.gym import ExplorationEnv


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--steps", type=int, default=3000)
    args = parser.parse_args()
    env = ExplorationEnv("maze", robots=3, view=5, max_steps=args.steps)
    obs, info = env.reset(seed=0)
    total = 0.0
    for step in range(1, args.steps + 1):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += reward
        if terminated or truncated:
            break
    print(
        f"{step} steps, {100 * info['known_fraction']:.1f}% of the maze known, total reward {total:.1f}"
    )


if __name__ == "__main__":
    main()
