"""rospy helpers of polyhedral_exploration: TUM RGB-D folders to bags, lockstep playback."""
