// psdr-restir's public surface in one include, <psdr/psdr.h>: load a scene (a file or JSON in
// memory), select parameters by name, render, backward, and the optimisation loop.
// docs/architecture.md ("The facade") says what is behind it.
#pragma once
#include <psdr/apps/facade/session.h>
#include <psdr/apps/optimize/optimization_loop.h>
#include <psdr/core/error.h>
#include <psdr/core/image.h>
#include <psdr/core/io/scene_loader.h>
#include <psdr/core/loss.h>
#include <psdr/integrators/pipeline/gradient_renderer.h>
