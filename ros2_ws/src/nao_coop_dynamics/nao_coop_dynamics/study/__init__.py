"""The study of Fig. 14-15 (and the redundant study): trajectories, jobs, output and findings."""
