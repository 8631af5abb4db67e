# Module sim_physics: sources are added by its owner.
