#pragma once
// The former name of the search context (search_context.hpp), kept while solvers move over.
#include "arcik/ik/search_context.hpp"
