# Module sim_writer: sources are added by its owner.
