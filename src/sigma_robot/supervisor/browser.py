"""Headless Chromium through Selenium (Debian's chromium, chromium-driver, python3-selenium), for
the web page's tests and screenshots."""
import shutil


def headless_chromium(width=1280, height=900):
    """A selenium webdriver for headless Chromium; raises RuntimeError naming what is missing."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    binary = shutil.which('chromium')
    driver = shutil.which('chromedriver')
    if binary is None or driver is None:
        raise RuntimeError('headless browser: %s not found (install the Debian packages chromium '
                           'and chromium-driver)' % ('chromium' if binary is None else 'chromedriver'))
    opts = webdriver.ChromeOptions()
    opts.binary_location = binary
    for a in ('--headless=new', '--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage',
              '--window-size=%d,%d' % (width, height)):
        opts.add_argument(a)
    return webdriver.Chrome(service=Service(driver), options=opts)
