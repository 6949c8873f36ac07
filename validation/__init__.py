"""ActiveArm validation: the metrics of validation.md (``metrics``), the
scenario runner driving the packaged FMU with fmpy (``runner``) and the report
(``report``). Run everything with ``bash scripts/report.sh``."""
