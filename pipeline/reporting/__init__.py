"""The reports: the overview of every summary, the PDF report, its checks, the HTML pages
of the tables, the real-browser walk of the HTML report, with the figure captions
(``captions/``) and templates (``templates/``)."""
