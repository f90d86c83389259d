"""gouge reports: figures and key numbers of a campaign folder (see reports/README.md)."""
