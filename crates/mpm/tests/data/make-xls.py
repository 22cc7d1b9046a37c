"""Writes unit-7.xls beside this script: the historian example's data file
(examples/historian/unit-7.csv) as a legacy Excel 97-2003 workbook, the format
no Rust writer at hand produces. The time column as date cells (yyyy-mm-dd
hh:mm:ss), numbers as number cells, anything else as text, empty cells not
written; one sheet, `unit-7`. Run once (xlwt 1.3.0 from PyPI); the test
`workbooks::the_historian_example_as_xls_gives_the_csvs_report` reads it.
"""
import csv
import datetime
import pathlib

import xlwt

here = pathlib.Path(__file__).resolve().parent
source = here / "../../../../examples/historian/unit-7.csv"
book = xlwt.Workbook()
sheet = book.add_sheet("unit-7")
date = xlwt.easyxf(num_format_str="yyyy-mm-dd hh:mm:ss")
with open(source, newline="") as f:
    for r, row in enumerate(csv.reader(f)):
        for c, cell in enumerate(row):
            if cell == "":
                continue
            if r > 0 and c == 0:
                stamp = datetime.datetime.strptime(cell, "%Y-%m-%dT%H:%M:%SZ")
                sheet.write(r, c, stamp, date)
                continue
            try:
                sheet.write(r, c, float(cell))
            except ValueError:
                sheet.write(r, c, cell)
book.save(str(here / "unit-7.xls"))
