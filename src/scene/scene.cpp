#include "smawave/scene/scene.hpp"
