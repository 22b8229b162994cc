"""Option-PPO training: rollouts, SMDP advantages, losses, run directories."""
