from glob import glob

from setuptools import find_packages, setup

package_name = 'ts_selector'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ts-imitation maintainers',
    maintainer_email='maintainers@ts-imitation.invalid',
    description='Task space selector (DTW variance, attention, blending) and ts_select.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'selector = ts_selector.selector_node:main',
            'ts_select = ts_selector.cli:main',
        ],
    },
)
