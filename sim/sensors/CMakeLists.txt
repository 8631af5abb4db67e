# Module sim_sensors: sources are added by its owner.
