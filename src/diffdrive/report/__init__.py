"""The reproduction report: figure jobs, the runner, results.json and index.html."""
