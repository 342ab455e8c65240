#pragma once
// The `caustica` subcommands. Each registers its options on the CLI11 app and returns the
// function that runs it; errors are thrown as Error and become one line and exit code 2.
#include <functional>

#include <CLI/CLI.hpp>

namespace caustica::cli {

using Run = std::function<int()>;

Run addBake(CLI::App& app);
Run addMerge(CLI::App& app);
Run addBakeAll(CLI::App& app);
Run addStamp(CLI::App& app);
Run addInfo(CLI::App& app);
Run addInspect(CLI::App& app);
Run addQuery(CLI::App& app);
Run addRender(CLI::App& app);
Run addReference(CLI::App& app);
Run addCompare(CLI::App& app);
Run addView(CLI::App& app);
Run addLive(CLI::App& app);
Run addCurvature(CLI::App& app);
Run addExport(CLI::App& app);
Run addPlot(CLI::App& app);
Run addBenchLive(CLI::App& bench);
Run addBenchTrace(CLI::App& bench);
Run addBenchLookup(CLI::App& bench);
Run addBenchDecode(CLI::App& bench);
Run addBenchInscatter(CLI::App& bench);

}  // namespace caustica::cli
