# Scene "campus": objects placed along any route (sim/render/scene_loader.cc).
name: campus
