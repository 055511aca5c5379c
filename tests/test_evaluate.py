"""Evaluation: episodes side by side give exactly the outcomes of one episode at a time."""
import numpy as np

from cgcivl.evaluate import Evaluator, episode_seed


def oracle_policy(env):
    """Point-maze actions towards the BFS oracle subgoal of each (xy, goal) pair, noisy enough that
    episodes differ: a policy that succeeds often, with outcomes that depend on the seed."""
    maze = env.unwrapped

    def policy(obs, goals):
        out = []
        for xy, goal in zip(obs, goals):
            sub, _ = maze.get_oracle_subgoal(xy[:2], goal[:2])
            d = sub - xy[:2]
            out.append(d / (np.linalg.norm(d) + 1e-6))
        return np.asarray(out)
    return policy


def test_side_by_side_equals_one_at_a_time():
    ev = Evaluator("pointmaze-medium-navigate-v0", num_episodes=3, tasks=[1, 2])
    policy = oracle_policy(ev.envs[0])
    for task in (1, 2):
        batched = ev.run_task(policy, task, run_seed=5, step=100, side_by_side=True)
        single = ev.run_task(policy, task, run_seed=5, step=100, side_by_side=False)
        assert batched == single
        assert all(r["success"] == 1.0 for r in batched)  # the oracle reaches medium-maze goals
        assert len({r["episode_length"] for r in batched}) > 1  # seeds make the episodes differ
    ev.close()


def test_episode_seeds_are_distinct_and_stable():
    seeds = {episode_seed(0, 1000, t, k) for t in range(1, 6) for k in range(50)}
    assert len(seeds) == 250
    assert episode_seed(3, 10, 2, 7) == episode_seed(3, 10, 2, 7)
