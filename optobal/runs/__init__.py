"""The run contract every robot shares, below every runner.

- `identity`: a scenario's flat dict and stable hash (`ScenarioIdentity`, `scenario_hash`);
- `disturbance`: the one vocabulary of disturbances (ball pendulum, push, none);
- `outcome`: the outcome words, every fall and divergence threshold, the verdict;
- `row`: the summary every run returns and the flat result row made of it;
- `output`: output folders and files (checked first, written atomically);
- `units`: physical constants with one home (gravity).

Nothing here imports another part of optobal except `optobal.errors`: the controllers
depend on this package, the experiments on the controllers, and nothing points back up.
"""
