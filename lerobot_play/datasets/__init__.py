"""Play datasets: the feature schema, episode writing, labelling. Import submodules directly."""
